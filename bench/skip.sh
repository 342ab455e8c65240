#!/usr/bin/env bash
# Measures what skipping saves (issue 5): bake time, asset size and error with and without
# each skip, on the same scenes, in one run. Writes out/bench/skip.csv and prints it.
#   bench/skip.sh            (after ./run.sh build)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${CAUSTICA_BUILD_DIR:-build}/bin/caustica
OUT=out/bench/skip
mkdir -p "$OUT"
csv=out/bench/skip.csv
echo "feature,variant,light_samples,bake_s,asset_bytes,rel_l1_vs_reference" > "$csv"

scene() {  # name caster-json bake-json
  printf '{"caster": %s, "bake": %s}\n' "$2" "$3" > "$OUT/$1.json"
  echo "$OUT/$1.json"
}
bake() {  # feature variant scene light plane... : bake, render at the light, compare with a reference
  local feature=$1 variant=$2 json=$3 light=$4 plane=$5; shift 5
  local t0 t1
  t0=$(date +%s.%N)
  "$B" bake "$json" -o "$OUT/$feature-$variant.caustic" --quiet "$@" > /dev/null
  t1=$(date +%s.%N)
  "$B" render "$OUT/$feature-$variant.caustic" --light "$light" $plane --res 64 -o "$OUT/$feature-$variant.exr"
  [ -f "$OUT/$feature-ref.exr" ] || "$B" reference "$json" --light "$light" $plane --res 64 --photons 4000000 --quiet -o "$OUT/$feature-ref.exr"
  local err samples bytes
  err=$("$B" compare "$OUT/$feature-$variant.exr" "$OUT/$feature-ref.exr" | sed 's/.*"rel_l1":\([^,]*\).*/\1/')
  samples=$("$B" info "$OUT/$feature-$variant.caustic" | sed 's/.*"light_samples":\([0-9]*\).*/\1/')
  bytes=$(stat -c %s "$OUT/$feature-$variant.caustic")
  echo "$feature,$variant,$samples,$(echo "$t1 - $t0" | bc),$bytes,$err" | tee -a "$csv"
}

sphere='{"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}}'
behind="--plane -0.75,-1.25,-1.77,0.3,0.5,0.71 --up 0,1,0 --extent 0.8"  # 2.5 behind, facing L
vol='"volume": {"type": "grid", "resolution": 64, "radius": 3}, "photons": 300000, "fresnel": false'
bake symmetry none "$(scene sym-none "$sphere" "{\"lights\": {\"level\": 1}, $vol, \"symmetry\": \"none\"}")" 0.3,0.5,0.71 "$behind"
bake symmetry auto "$(scene sym-auto "$sphere" "{\"lights\": {\"level\": 1}, $vol, \"symmetry\": \"auto\"}")" 0.3,0.5,0.71 "$behind"

cube='{"mesh": "../../../samples/meshes/cube.obj", "transform": {"rotate_deg": [20, 35, 10]}, "material": {"type": "dielectric", "ior": 1.5}}'
down="--plane 0,0,-1.5,0,0,1 --up 0,1,0 --extent 2"
cvol='"volume": {"type": "grid", "resolution": 48, "radius": 3}, "photons": 100000, "fresnel": true, "symmetry": "none"'
bake domain sphere "$(scene dom-sphere "$cube" "{\"lights\": {\"level\": 2}, $cvol}")" 0.2,0.1,1 "$down"
bake domain hemisphere "$(scene dom-hemi "$cube" "{\"lights\": {\"level\": 2, \"domain\": {\"type\": \"hemisphere\", \"up\": [0,0,1]}}, $cvol}")" 0.2,0.1,1 "$down"
bake domain cone30 "$(scene dom-cone "$cube" "{\"lights\": {\"level\": 2, \"domain\": {\"type\": \"cone\", \"axis\": [0,0,1], \"angle_deg\": 30}}, $cvol}")" 0.2,0.1,1 "$down"

# Incremental: level 1 from scratch, then level 2 reusing it, against level 2 from scratch.
scene reuse-l1 "$cube" "{\"lights\": {\"level\": 1}, $cvol}" > /dev/null
"$B" bake "$OUT/reuse-l1.json" -o "$OUT/reuse-l1.caustic" --quiet > /dev/null
bake reuse scratch "$(scene reuse-l2 "$cube" "{\"lights\": {\"level\": 2}, $cvol}")" 0.2,0.1,1 "$down"
bake reuse incremental "$OUT/reuse-l2.json" 0.2,0.1,1 "$down" --reuse "$OUT/reuse-l1.caustic"
cmp "$OUT/reuse-scratch.caustic" "$OUT/reuse-incremental.caustic" && echo "reuse: byte-identical to the bake from scratch"

# Russian roulette on a strongly absorbing glass.
dark='{"mesh": "../../../samples/meshes/bunny.obj", "material": {"type": "dielectric", "ior": 1.5, "absorption": [0.8, 0.8, 0.8]}}'
dvol='"volume": {"type": "grid", "resolution": 48, "radius": 2}, "photons": 200000, "fresnel": true, "symmetry": "none"'
floor="--plane 2,0,2,0,1,0 --up 0,0,-1 --extent 7"
bake roulette on "$(scene rr "$dark" "{\"lights\": {\"level\": 0}, $dvol}")" -1,1.1,-0.7 "$floor"
bake roulette off "$OUT/rr.json" -1,1.1,-0.7 "$floor" --no-roulette
echo "wrote $csv"
