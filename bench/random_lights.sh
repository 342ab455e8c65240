#!/usr/bin/env bash
# Error between light samples over random lights: each ASSET rendered on the floor (y = 0) under
# the bunny at 8 random light directions above it (seeded; y > 0.35), against the live mode at
# M = 1024 (flux splat; 3 % from a 2.6e8-photon truth on this floor) as the reference. Prints
# per light and the mean rel. L1 (full resolution and 4 x 4-averaged pixels) of each asset.
#
#   bench/random_lights.sh ASSET...      (after ./run.sh build; assets of the glass bunny, fresnel off)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${CAUSTICA_BUILD_DIR:-$PWD/build}/bin/caustica
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
printf '{"caster": {"mesh": "%s/samples/meshes/bunny.obj", "material": {"type": "dielectric", "ior": 1.5}}, "bake": {"fresnel": false}}\n' "$PWD" > "$W/live.json"
rel_l1() { "$B" compare "$1" "$2" "${@:3}" | sed 's/.*"rel_l1":\([^,]*\),.*/\1/'; }
declare -A full block
lights=(-0.716987,0.566264,-0.406540 -0.452491,0.888743,0.073398 -0.184123,0.982557,0.026106 0.260336,0.891469,-0.370820
        -0.602949,0.717844,0.348069 0.539378,0.351423,-0.765227 -0.400306,0.912548,-0.083733 -0.836855,0.540739,-0.085298)
for L in "${lights[@]}"; do
  IFS=, read -r lx ly lz <<< "$L"
  # The floor point under the bunny's centre (-0.005, 4.83, 0.04) along the light.
  cx=$(echo "-0.005 - 4.83 / $ly * $lx" | bc -l) cz=$(echo "0.04 - 4.83 / $ly * $lz" | bc -l)
  plane=(--plane "$cx,0,$cz,0,1,0" --up 0,0,-1 --extent 10 --res 128)
  "$B" live "$W/live.json" --light "$L" "${plane[@]}" --rays 1024 --splat flux -o "$W/truth.exr" > /dev/null
  line="$L"
  for a in "$@"; do
    "$B" render "$a" --light "$L" "${plane[@]}" -o "$W/a.exr"
    f=$(rel_l1 "$W/a.exr" "$W/truth.exr") b=$(rel_l1 "$W/a.exr" "$W/truth.exr" --block 4)
    full[$a]="${full[$a]:-} $f" block[$a]="${block[$a]:-} $b"
    line="$line  $(printf '%.3f/%.3f' "$f" "$b")"
  done
  echo "$line"
done
for a in "$@"; do
  echo "$a: mean rel. L1 $(echo "${full[$a]}" | awk '{s=0; for (i=1;i<=NF;i++) s+=$i; printf "%.3f", s/NF}') (4 x 4: $(echo "${block[$a]}" | awk '{s=0; for (i=1;i<=NF;i++) s+=$i; printf "%.3f", s/NF}'))"
done
