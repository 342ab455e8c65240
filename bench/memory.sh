#!/usr/bin/env bash
# Memory against error (issue 5; the counterpart of paper 003 Figure 11): grid, shell and vdb volumes
# at several resolutions and three encodings, on the glass ball against the closed form and on
# the bunny against a brute-force reference, at a light direction that is a baked sample (so
# the error is the volume's alone). Writes out/bench/memory.csv and memory_{sphere,bunny}.png.
#   bench/memory.sh            (after ./run.sh build)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${CAUSTICA_BUILD_DIR:-build}/bin/caustica
OUT=out/bench/memory
mkdir -p "$OUT"
csv=out/bench/memory.csv
echo "scene,volume,resolution,encoding,bytes_per_sample,rel_l1" > "$csv"

run() {  # scene-name caster-json bake-prefix light plane truth volume-json label encoding
  local name=$1 caster=$2 bake=$3 light=$4 plane=$5 truth=$6 vol=$7 label=$8 enc=$9
  local json="$OUT/$name-$label-$enc.json" asset="$OUT/$name.caustic"
  printf '{"caster": %s, "bake": {%s, "volume": %s}}\n' "$caster" "$bake" "${vol%\}}, \"encoding\": \"$enc\"}" > "$json"
  "$B" bake "$json" -o "$asset" --quiet > /dev/null
  "$B" render "$asset" --light "$light" $plane --res 64 -o "$OUT/$name.exr"
  local err bytes
  err=$("$B" compare "$OUT/$name.exr" "$truth" | sed 's/.*"rel_l1":\([^,]*\).*/\1/')
  bytes=$("$B" info "$asset" | sed 's/.*"bytes_per_sample":\([0-9]*\).*/\1/')
  echo "$name,${label%%-*},${label#*-},$enc,$bytes,$err" | tee -a "$csv"
}

# Glass ball, light along +z (its one sample, by symmetry), plane 2.5 behind: closed form.
sphere='{"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}}'
splane="--plane 0,0,-2.5,0,0,1 --up 0,1,0 --extent 0.8"
printf '{"caster": %s, "bake": {"fresnel": false}}\n' "$sphere" > "$OUT/sphere-truth.json"
"$B" reference "$OUT/sphere-truth.json" --light 0,0,1 $splane --res 64 --closed-form -o "$OUT/sphere-truth.exr"
sbake='"lights": {"level": 0}, "photons": 1000000, "fresnel": false'
# Bunny, light along its level-0 sample 0, floor under it: a 1.6e7-photon reference.
bunny='{"mesh": "../../../samples/meshes/bunny.obj", "material": {"type": "dielectric", "ior": 1.5}}'
light0=-0.5257311,0.8506508,0
bplane="--plane 3,0,0,0,1,0 --up 0,0,-1 --extent 6"
bbake='"lights": {"level": 0}, "photons": 300000, "fresnel": true, "symmetry": "none"'
[ -f "$OUT/bunny-truth.exr" ] || {
  printf '{"caster": %s, "bake": {"fresnel": true}}\n' "$bunny" > "$OUT/bunny-truth.json"
  "$B" reference "$OUT/bunny-truth.json" --light $light0 $bplane --res 64 --photons 16000000 --quiet -o "$OUT/bunny-truth.exr"
}
for enc in float half rgb9e5; do
  for n in 32 48 64 96 128; do
    run sphere "$sphere" "$sbake" 0,0,1 "$splane" "$OUT/sphere-truth.exr" "{\"type\": \"grid\", \"resolution\": $n, \"radius\": 3}" "grid-$n" $enc
  done
  for sl in 12:3 16:4 24:4 32:5 48:5; do
    run sphere "$sphere" "$sbake" 0,0,1 "$splane" "$OUT/sphere-truth.exr" \
        "{\"type\": \"shells\", \"shells\": ${sl%:*}, \"level\": ${sl#*:}, \"radius\": 3}" "shells-${sl/:/x}" $enc
  done
  for vc in 0.1:0 0.1:0.05 0.05:0 0.05:0.05 0.05:0.1 0.04:0.05; do
    run sphere "$sphere" "$sbake" 0,0,1 "$splane" "$OUT/sphere-truth.exr" \
        "{\"type\": \"vdb\", \"voxel\": ${vc%:*}, \"coarsen\": ${vc#*:}, \"radius\": 3}" "vdb-v${vc%:*}_c${vc#*:}" $enc
  done
  for n in 32 64 96; do
    run bunny "$bunny" "$bbake" $light0 "$bplane" "$OUT/bunny-truth.exr" "{\"type\": \"grid\", \"resolution\": $n, \"radius\": 1.5}" "grid-$n" $enc
  done
  for sl in 16:4 32:5; do
    run bunny "$bunny" "$bbake" $light0 "$bplane" "$OUT/bunny-truth.exr" \
        "{\"type\": \"shells\", \"shells\": ${sl%:*}, \"level\": ${sl#*:}, \"radius\": 1.5}" "shells-${sl/:/x}" $enc
  done
  for vc in 0.05:0 0.05:0.05 0.03:0 0.03:0.05; do
    run bunny "$bunny" "$bbake" $light0 "$bplane" "$OUT/bunny-truth.exr" \
        "{\"type\": \"vdb\", \"voxel\": ${vc%:*}, \"coarsen\": ${vc#*:}, \"radius\": 1.5}" "vdb-v${vc%:*}_c${vc#*:}" $enc
  done
done
for scene in sphere bunny; do
  { head -1 "$csv"; grep "^$scene," "$csv"; } > "$OUT/$scene.csv"
  "$B" plot "$OUT/$scene.csv" -x bytes_per_sample -y rel_l1 --series volume encoding \
       --title "$scene: error against bytes per light sample" -o "out/bench/memory_$scene.png"
done
echo "wrote $csv, out/bench/memory_sphere.png, out/bench/memory_bunny.png"
