#!/usr/bin/env bash
# Sparse (vdb) volumes near a focus (issue 15): the glass ball's plane 1.3 r_b behind its centre,
# against the exact pixel means (reference --closed-form), bytes per light sample and rel. L1 for
# a few voxel / level / radius choices. Prints CSV lines: voxel,levels,coarsen,radius,bytes,rel_l1
#   bench/near_focus.sh            (after ./run.sh build; the radius-3 bake needs ~6 GB and 30 s)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${CAUSTICA_BUILD_DIR:-build}/bin/caustica
OUT=out/bench/near_focus
mkdir -p "$OUT"
sphere='{"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}}'
plane="--plane 0,0,-1.3,0,0,1 --up 0,1,0 --extent 0.8 --res 64"
printf '{"caster": %s, "bake": {"fresnel": false}}\n' "$sphere" > "$OUT/truth.json"
"$B" reference "$OUT/truth.json" --light 0,0,1 $plane --closed-form -o "$OUT/truth.exr"
echo "voxel,levels,coarsen,radius,bytes_per_sample,rel_l1"
for cfg in 0.025:3:0.05:1.5 0.0125:4:0:1.5 0.0125:4:0.05:1.5 0.025:3:0.05:3 0.0125:4:0.05:3; do
  IFS=: read -r voxel levels coarsen radius <<< "$cfg"
  printf '{"caster": %s, "bake": {"lights": {"level": 0}, "photons": 1000000, "fresnel": false, "volume": {"type": "vdb", "voxel": %s, "levels": %s, "coarsen": %s, "radius": %s}}}\n' \
    "$sphere" "$voxel" "$levels" "$coarsen" "$radius" > "$OUT/scene.json"
  "$B" bake "$OUT/scene.json" -o "$OUT/asset.caustic" --quiet > /dev/null
  "$B" render "$OUT/asset.caustic" --light 0,0,1 $plane -o "$OUT/asset.exr"
  bytes=$("$B" info "$OUT/asset.caustic" | sed 's/.*"bytes_per_sample":\([0-9]*\).*/\1/')
  err=$("$B" compare "$OUT/asset.exr" "$OUT/truth.exr" | sed 's/.*"rel_l1":\([^,]*\).*/\1/')
  echo "$voxel,$levels,$coarsen,$radius,$bytes,$err"
done
