#!/usr/bin/env bash
# Run time against error (issue 6): every method of Caustica measured for its error against
# truth and for what it costs, written as out/bench/sweep.csv and log-log PNG plots.
#
#   ./run.sh bench            (set-up, build, then this script)
#   bench/sweep.sh [--quick | --smoke]  after ./run.sh build; --quick: a few points per curve;
#                   --smoke: the analytic ball and the fog alone, one point per curve, into
#                   out/bench-smoke (ctest run_sh.bench_smoke: every section and plot runs)
#
# Scenes and their truth:
#   sphere  the analytic glass ball (R = 1, n = 1.5, no Fresnel): the exact ball-lens irradiance
#           on a plane 2.5 behind it (caustica reference --closed-form)
#   bunny   the glass bunny on its floor (no Fresnel, so that the live mode and the photons
#           follow the same paths): a 1.6e7-photon reference, seed 99, cached in out/bench/truth
#   ring    the metal ring's cardioid on its base plane: a 1.6e7-photon reference, cached
# Methods (column `method`), one curve per `variant`:
#   bake       photons x volume (grid, shells, vdb): the render at one light direction against
#              truth, against the bake's wall time
#   lookup     rotated / blend / nearest (variant) x representation (param): error against lookups per second
#              (caustica bench lookup, one thread, random points) and against bytes per sample
#   live       rays x splat x device (cpu, vulkan): error against seconds per frame
#              (caustica bench live, median of 5 frames)
#   wavefront  wavefront light samples (variant: M rays, with or without derivatives; param: the
#              light level, or "adaptive"), lit between samples: error against bytes per sample and
#              bake seconds; variant suffix "-4x4" for the error over 4 x 4-averaged pixels. The ball
#              at 2.0, 1.3 and 1.1 behind its centre (scene sphere-2.0, ...) against the exact
#              closed form
#   reference  the brute-force reference's own convergence with photon count (seed 1 against
#              the seed-99 truth)
#   inscatter  volume caustics (issue 13): the in-scattered radiance seen by a camera. Scene fog:
#              the ball in a thin medium, its camera's central row against the closed form
#              (reference --inscatter --closed-form; compare --row); scene pool: the water surface
#              (samples/water_surface.json) seen from under water, against a 4e6-photon
#              in-scattering reference (cached). Variants: baked-grid/shells/vdb (bake seconds),
#              beams-eq4 / beams-eq5 (live --inscatter, param M: seconds per frame of the beam
#              pass, trace included), reference (photons)
# Every row: wall and CPU seconds and peak resident memory of the command that made the result
# (GNU time), and the metrics of `caustica compare` (rel_l1, rel_l2, max_abs, psnr, energy_ratio).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
B=${CAUSTICA_BUILD_DIR:-$ROOT/build}/bin/caustica
QUICK=0 SMOKE=0
case "${1:-}" in
  "") ;;
  --quick) QUICK=1 ;;
  --smoke) QUICK=1 SMOKE=1 ;;
  *) echo "usage: bench/sweep.sh [--quick | --smoke] (got '$1')" >&2; exit 2 ;;
esac
[ $# -le 1 ] || { echo "usage: bench/sweep.sh [--quick | --smoke]: one option at most" >&2; exit 2; }
OUT=$ROOT/out/bench
[ $SMOKE = 1 ] && OUT=$ROOT/out/bench-smoke
# The meshes' scenes (bunny, ring) and the pool, whose truths take minutes: not in a smoke run.
MESHES="bunny ring"
[ $SMOKE = 1 ] && MESHES=""
W=$OUT/sweep
TRUTH=$OUT/truth
mkdir -p "$W" "$TRUTH"
CSV=$OUT/sweep.csv
echo "scene,method,variant,param,wall_s,cpu_s,peak_mb,bytes,rate_per_s,rel_l1,rel_l2,max_abs,psnr,energy_ratio" > "$CSV"
command -v /usr/bin/time >/dev/null || { echo "bench/sweep.sh needs GNU time (Debian package 'time')" >&2; exit 2; }

# measure CMD...: runs it, sets WALL CPU PEAK (MB).
measure() {
  /usr/bin/time -f '%e %U %S %M' -o "$W/time.txt" "$@" > "$W/last.log" 2>&1 || { cat "$W/last.log" >&2; return 1; }
  read -r wall user sys rss < "$W/time.txt"
  WALL=$wall CPU=$(echo "$user + $sys" | bc) PEAK=$(echo "scale=1; $rss / 1024" | bc)
}
# metrics IMAGE TRUTH -> "rel_l1,rel_l2,max_abs,psnr,energy_ratio"
metrics() {
  "$B" compare "$1" "$2" | sed 's/.*"rel_l1":\([^,]*\),"rel_l2":\([^,]*\),"max_abs":\([^,]*\),"psnr":\([^,]*\),"energy_ratio":\([^}]*\)}.*/\1,\2,\3,\4,\5/'
}
row() { echo "$*" | tee -a "$CSV"; }
json_field() { sed "s/.*\"$1\":\([^,}]*\).*/\1/"; }

# --- Scenes -----------------------------------------------------------------------------------
# name, caster JSON, light, receiver plane arguments, bake settings shared by every bake
SPHERE_CASTER='{"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}}'
SPHERE_LIGHT=0,0,1
SPHERE_PLANE="--plane 0,0,-2.5,0,0,1 --up 0,1,0 --extent 0.8 --res 64"
# For the lookup methods the ball is baked without symmetry (level 1) and lit between samples.
SPHERE_L2=0.3030,0.5051,0.8081
SPHERE_PLANE2="--plane -0.7576,-1.2627,-2.0203,0.3030,0.5051,0.8081 --up 0,1,0 --extent 0.8 --res 64"
BUNNY_CASTER="{\"mesh\": \"$ROOT/samples/meshes/bunny.obj\", \"material\": {\"type\": \"dielectric\", \"ior\": 1.5}}"
BUNNY_LIGHT=-1,1.1,-0.7
BUNNY_PLANE="--plane 2,0,2,0,1,0 --up 0,0,-1 --extent 7 --res 64"
RING_CASTER="{\"mesh\": \"$ROOT/samples/meshes/ring.obj\", \"material\": {\"type\": \"metal\", \"reflectance\": [0.95, 0.8, 0.5]}}"
RING_LIGHT=1,0,0.45
RING_PLANE="--plane 0,0,-0.25,0,0,1 --up 0,1,0 --extent 1.1 --res 64"

scene_json() {  # file caster bake-json
  printf '{"caster": %s, "bake": %s}\n' "$2" "$3" > "$1"
}

# --- Truth ------------------------------------------------------------------------------------
scene_json "$W/sphere_truth.json" "$SPHERE_CASTER" '{"fresnel": false}'
"$B" reference "$W/sphere_truth.json" --light $SPHERE_LIGHT $SPHERE_PLANE --closed-form -o "$TRUTH/sphere.exr"
"$B" reference "$W/sphere_truth.json" --light $SPHERE_L2 $SPHERE_PLANE2 --closed-form -o "$TRUTH/sphere_between.exr"
for s in $MESHES; do
  caster_var=${s^^}_CASTER light_var=${s^^}_LIGHT plane_var=${s^^}_PLANE
  scene_json "$W/${s}_truth.json" "${!caster_var}" '{"fresnel": false, "seed": 99}'
  if [ ! -f "$TRUTH/$s.exr" ]; then
    echo "[sweep] $s: 1.6e7-photon truth (once; cached in $TRUTH)"
    "$B" reference "$W/${s}_truth.json" --light "${!light_var}" ${!plane_var} --photons 16000000 --quiet -o "$TRUTH/$s.exr"
  fi
done

# --- Bake: photons x volume -------------------------------------------------------------------
bake_point() {  # scene caster light plane truth level photons label volume-json
  local scene=$1 caster=$2 light=$3 plane=$4 truth=$5 level=$6 photons=$7 label=$8 vol=$9
  local json=$W/${scene}_${label}_$photons.json asset=$W/${scene}_${label}.caustic
  scene_json "$json" "$caster" "{\"lights\": {\"level\": $level}, \"photons\": $photons, \"fresnel\": false, \"volume\": $vol}"
  measure "$B" bake "$json" -o "$asset" --quiet
  local wall=$WALL cpu=$CPU peak=$PEAK
  "$B" render "$asset" --light "$light" $plane -o "$W/render.exr"
  local bytes
  bytes=$("$B" info "$asset" | json_field bytes)
  row "$scene,bake,$label,$photons,$wall,$cpu,$peak,$bytes,,$(metrics "$W/render.exr" "$truth")"
}
if [ $QUICK = 1 ]; then SPHOTONS="100000 400000"; MPHOTONS="20000"; else SPHOTONS="100000 300000 1000000 3000000"; MPHOTONS="20000 60000 200000"; fi
[ $SMOKE = 1 ] && SPHOTONS="20000" MPHOTONS=""
for p in $SPHOTONS; do
  for v in "grid-48:{\"type\": \"grid\", \"resolution\": 48}" "grid-96:{\"type\": \"grid\", \"resolution\": 96}" \
           "shells-24x4:{\"type\": \"shells\", \"shells\": 24, \"level\": 4}" "shells-48x5:{\"type\": \"shells\", \"shells\": 48, \"level\": 5}" \
           "vdb-0.05:{\"type\": \"vdb\", \"voxel\": 0.05}"; do
    bake_point sphere "$SPHERE_CASTER" $SPHERE_LIGHT "$SPHERE_PLANE" "$TRUTH/sphere.exr" 0 "$p" "${v%%:*}" "${v#*:}"
  done
done
for p in $MPHOTONS; do
  for v in "grid-64:{\"type\": \"grid\", \"resolution\": 64}" "vdb-0.1:{\"type\": \"vdb\", \"voxel\": 0.1}"; do
    bake_point bunny "$BUNNY_CASTER" $BUNNY_LIGHT "$BUNNY_PLANE" "$TRUTH/bunny.exr" 1 "$p" "${v%%:*}" "${v#*:}"
  done
  for v in "grid-64:{\"type\": \"grid\", \"resolution\": 64, \"radius\": 1.5}" "vdb-0.02:{\"type\": \"vdb\", \"voxel\": 0.02, \"radius\": 1.5}"; do
    bake_point ring "$RING_CASTER" $RING_LIGHT "$RING_PLANE" "$TRUTH/ring.exr" 2 "$((p * 5))" "${v%%:*}" "${v#*:}"
  done
done

# --- Lookup: method x representation (the last, largest bakes; the ball without symmetry) -----
lookup_points() {  # scene asset light plane truth label
  local scene=$1 asset=$2 light=$3 plane=$4 truth=$5 label=$6
  "$B" bench lookup "$asset" --light "$light" --points $([ $SMOKE = 1 ] && echo 4096 || echo 262144) --repeats $([ $SMOKE = 1 ] && echo 1 || echo 5) > "$W/lookup.json"
  local bytes dense
  bytes=$(json_field bytes_per_sample < "$W/lookup.json")
  dense=$(json_field dense_trilinear_per_s < "$W/lookup.json")
  row "$scene,lookup,dense-trilinear-fetch,$label,,,,$bytes,$dense,,,,,"
  for m in rotated blend nearest; do
    local rate
    rate=$(json_field ${m}_per_s < "$W/lookup.json")
    measure "$B" render "$asset" --light "$light" $plane --method $m -o "$W/render.exr"
    row "$scene,lookup,$m,$label,$WALL,$CPU,$PEAK,$bytes,$rate,$(metrics "$W/render.exr" "$truth")"
  done
}
for v in "grid-64:{\"type\": \"grid\", \"resolution\": 64}" "shells-24x4:{\"type\": \"shells\", \"shells\": 24, \"level\": 4}" \
         "vdb-0.05:{\"type\": \"vdb\", \"voxel\": 0.05}" "grid-64-float:{\"type\": \"grid\", \"resolution\": 64, \"encoding\": \"float\"}"; do
  json=$W/sphere_lookup_${v%%:*}.json
  scene_json "$json" "$SPHERE_CASTER" "{\"lights\": {\"level\": 1}, \"photons\": $([ $SMOKE = 1 ] && echo 20000 || echo 300000), \"fresnel\": false, \"symmetry\": \"none\", \"volume\": ${v#*:}}"
  "$B" bake "$json" -o "$W/sphere_lookup.caustic" --quiet > /dev/null
  lookup_points sphere "$W/sphere_lookup.caustic" $SPHERE_L2 "$SPHERE_PLANE2" "$TRUTH/sphere_between.exr" "${v%%:*}"
done
if [ $SMOKE = 0 ]; then
  lookup_points bunny "$W/bunny_grid-64.caustic" $BUNNY_LIGHT "$BUNNY_PLANE" "$TRUTH/bunny.exr" grid-64
  lookup_points bunny "$W/bunny_vdb-0.1.caustic" $BUNNY_LIGHT "$BUNNY_PLANE" "$TRUTH/bunny.exr" vdb-0.1
fi

# --- Wavefront light samples: M x derivatives x light level ---------------------------------------
wave_point() {  # scene caster level-json volume-json label param lights planes... (light:plane:truth)
  local scene=$1 caster=$2 lights=$3 vol=$4 label=$5 param=$6
  shift 6
  local json=$W/${scene}_wave.json asset=$W/${scene}_wave.caustic
  scene_json "$json" "$caster" "{\"lights\": $lights, \"fresnel\": false, \"symmetry\": \"none\", \"volume\": $vol}"
  measure "$B" bake "$json" -o "$asset" --quiet
  local wall=$WALL cpu=$CPU peak=$PEAK bytes
  bytes=$("$B" info "$asset" | json_field bytes_per_sample)
  for target in "$@"; do  # name|light|plane|truth
    IFS='|' read -r name light plane truth <<< "$target"
    "$B" render "$asset" --light "$light" $plane -o "$W/render.exr"
    row "$name,wavefront,$label,$param,$wall,$cpu,$peak,$bytes,,$(metrics "$W/render.exr" "$truth")"
    row "$name,wavefront,$label-4x4,$param,$wall,$cpu,$peak,$bytes,,$("$B" compare "$W/render.exr" "$truth" --block 4 | sed 's/.*"rel_l1":\([^,]*\),"rel_l2":\([^,]*\),"max_abs":\([^,]*\),"psnr":\([^,]*\),"energy_ratio":\([^}]*\)}.*/\1,\2,\3,\4,\5/')"
  done
}
SPHERE_TARGETS=()
for d in 2.0 1.3 1.1; do
  c=$(echo "-$d * 0.3030,-$d * 0.5051,-$d * 0.8081" | tr ',' '\n' | bc -l | paste -sd,)
  plane="--plane $c,0.3030,0.5051,0.8081 --up 0,1,0 --extent 0.8 --res 64"
  [ -f "$TRUTH/sphere_$d.exr" ] || "$B" reference "$W/sphere_truth.json" --light $SPHERE_L2 $plane --closed-form -o "$TRUTH/sphere_$d.exr"
  SPHERE_TARGETS+=("sphere-$d|$SPHERE_L2|$plane|$TRUTH/sphere_$d.exr")
done
WAVE_M="128 256 512"
[ $QUICK = 1 ] && WAVE_M="128"
[ $SMOKE = 1 ] && WAVE_M="64"
for m in $WAVE_M; do
  wave_point sphere "$SPHERE_CASTER" '{"level": 1}' "{\"type\": \"wavefront\", \"rays\": $m}" "M$m" 1 "${SPHERE_TARGETS[@]}"
done
BUNNY_TARGET="bunny|$BUNNY_LIGHT|$BUNNY_PLANE|$TRUTH/bunny.exr"
RING_TARGET="ring|$RING_LIGHT|$RING_PLANE|$TRUTH/ring.exr"
WAVE_LEVELS="1 2 3"
[ $QUICK = 1 ] && WAVE_LEVELS="1"
[ $SMOKE = 1 ] && WAVE_LEVELS=""
for level in $WAVE_LEVELS; do
  for d in false true; do
    label=M256$([ $d = true ] && echo -derivatives || true)
    wave_point bunny "$BUNNY_CASTER" "{\"level\": $level}" "{\"type\": \"wavefront\", \"rays\": 256, \"derivatives\": $d}" "$label" "$level" "$BUNNY_TARGET"
    wave_point ring "$RING_CASTER" "{\"level\": $level}" "{\"type\": \"wavefront\", \"rays\": 256, \"derivatives\": $d, \"radius\": 1.5}" "$label" "$level" "$RING_TARGET"
  done
done
if [ $QUICK = 0 ]; then
  for m in 128 512; do
    wave_point bunny "$BUNNY_CASTER" '{"level": 2}' "{\"type\": \"wavefront\", \"rays\": $m, \"derivatives\": true}" "M$m-derivatives" 2 "$BUNNY_TARGET"
  done
  wave_point bunny "$BUNNY_CASTER" '{"level": 4, "adaptive": {"tolerance": 0.05, "budget_mb": 600}}' \
    '{"type": "wavefront", "rays": 256, "derivatives": true}' M256-derivatives adaptive-4-600MB "$BUNNY_TARGET"
fi

# --- Live: rays x splat x device ----------------------------------------------------------------
live_points() {  # scene json light plane truth
  local scene=$1 json=$2 light=$3 plane=$4 truth=$5
  local rays_cpu="64 128 256 512" rays_gpu="64 128 256"
  [ $QUICK = 1 ] && rays_cpu="64 128" rays_gpu="64"
  [ $SMOKE = 1 ] && rays_cpu="64" rays_gpu="64"
  for device in cpu vulkan; do
    local rays=$rays_cpu
    [ $device = vulkan ] && rays=$rays_gpu
    for splat in flux vertex; do
      for m in $rays; do
        if ! "$B" bench live "$json" --rays $m --device $device --splat $splat --res 64 --repeats 5 > "$W/live.json" 2> "$W/live.err"; then
          echo "[sweep] $scene live on $device skipped: $(head -1 "$W/live.err")"
          continue 2
        fi
        local fps
        fps=$(json_field frames_per_s < "$W/live.json")
        measure "$B" live "$json" --light "$light" $plane --rays $m --device $device --splat $splat -o "$W/live.exr"
        row "$scene,live,$splat-$device,$m,$(echo "scale=6; 1 / $fps" | bc),$CPU,$PEAK,,$fps,$(metrics "$W/live.exr" "$truth")"
      done
    done
  done
}
live_points sphere "$W/sphere_truth.json" $SPHERE_LIGHT "$SPHERE_PLANE" "$TRUTH/sphere.exr"
for s in $MESHES; do
  light_var=${s^^}_LIGHT plane_var=${s^^}_PLANE
  live_points $s "$W/${s}_truth.json" "${!light_var}" "${!plane_var}" "$TRUTH/$s.exr"
done

# --- Reference: its own convergence ----------------------------------------------------------------
RPHOTONS="100000 400000 1600000"
[ $QUICK = 1 ] && RPHOTONS="100000 400000"
[ $SMOKE = 1 ] && RPHOTONS="100000"
for s in sphere $MESHES; do
  light_var=${s^^}_LIGHT plane_var=${s^^}_PLANE
  for p in $RPHOTONS; do
    measure "$B" reference "$W/${s}_truth.json" --light "${!light_var}" ${!plane_var} --photons $p --seed 1 --quiet -o "$W/ref.exr"
    row "$s,reference,photons,$p,$WALL,$CPU,$PEAK,,$(echo "scale=1; $p / $WALL" | bc),$(metrics "$W/ref.exr" "$TRUTH/$s.exr")"
  done
done

# --- In-scattering: baked, beams (eq. 4 and eq. 5), reference --------------------------------------
FOG="$ROOT/samples/glass_ball_fog.json"
FOG_MEDIUM='{"scattering": 0.05, "absorption": 0.01, "g": 0.3}'
FOG_CAM="--camera 4,0,-2.75,0,0,-2.75,24 --res 65"
POOL="$ROOT/samples/water_surface.json"
POOL_MEDIUM='{"scattering": 0.15, "absorption": [0.45, 0.08, 0.03], "g": 0.6, "region": {"type": "below", "point": [0, 0, 0], "normal": [0, 1, 0]}}'
POOL_LIGHT=0,1,1.6180339887  # a light sample of the pool's bake (level 0), so that baked is not blending
POOL_CAM="--camera 3.5,-0.9,0.5,0,-0.9,0,60 --res 96"
"$B" reference "$FOG" --light 0,0,1 --inscatter $FOG_CAM --closed-form -o "$TRUTH/fog_closed.exr"
POOLS=pool FOG_PHOTONS=1000000 FOG_VOLUMES="grid shells vdb" FOG_REFERENCE="250000 1000000"
[ $SMOKE = 1 ] && POOLS="" FOG_PHOTONS=50000 FOG_VOLUMES="grid" FOG_REFERENCE="50000"
if [ -n "$POOLS" ] && [ ! -f "$TRUTH/pool_inscatter.exr" ]; then
  echo "[sweep] pool: 4e6-photon in-scattering truth (once; cached in $TRUTH)"
  "$B" reference "$POOL" --light $POOL_LIGHT --inscatter $POOL_CAM --photons 4000000 --seed 99 --reach 3 --quiet -o "$TRUTH/pool_inscatter.exr"
fi
fog_row() { "$B" compare "$1" "$TRUTH/fog_closed.exr" --row 32 | sed 's/.*"rel_l1":\([^,]*\),"rel_l2":\([^,]*\),"max_abs":\([^,]*\),"psnr":\([^,]*\),"energy_ratio":\([^}]*\)}.*/\1,\2,\3,\4,\5/'; }
pool_row() { metrics "$1" "$TRUTH/pool_inscatter.exr"; }
for v in "grid:{\"type\": \"grid\", \"resolution\": 80, \"radius\": 5}" "shells:{\"type\": \"shells\", \"shells\": 48, \"level\": 5, \"radius\": 5}" \
         "vdb:{\"type\": \"vdb\", \"voxel\": 0.0625, \"radius\": 5}"; do
  [[ " $FOG_VOLUMES " == *" ${v%%:*} "* ]] || continue
  json=$W/fog_${v%%:*}.json
  python3 -c "import json,sys; s=json.load(open('$FOG')); s['bake']['volume']=json.loads(sys.argv[1]); json.dump(s, open('$json','w'))" "${v#*:}"
  measure "$B" bake "$json" -o "$W/fog.caustic" --photons $FOG_PHOTONS --quiet
  wall=$WALL cpu=$CPU peak=$PEAK
  "$B" render "$W/fog.caustic" --light 0,0,1 --inscatter $FOG_CAM --medium "$FOG_MEDIUM" -o "$W/inscatter.exr"
  row "fog,inscatter,baked-${v%%:*},$FOG_PHOTONS,$wall,$cpu,$peak,$("$B" info "$W/fog.caustic" | json_field bytes),,$(fog_row "$W/inscatter.exr")"
done
if [ -n "$POOLS" ]; then
  measure "$B" bake "$POOL" -o "$W/pool.caustic" --quiet
  wall=$WALL cpu=$CPU peak=$PEAK
  "$B" render "$W/pool.caustic" --light $POOL_LIGHT --inscatter $POOL_CAM --medium "$POOL_MEDIUM" -o "$W/inscatter.exr"
  row "pool,inscatter,baked-grid,1000000,$wall,$cpu,$peak,$("$B" info "$W/pool.caustic" | json_field bytes),,$(pool_row "$W/inscatter.exr")"
fi
if [ $QUICK = 1 ]; then BEAM_M="64 128"; else BEAM_M="64 128 256 512"; fi
[ $SMOKE = 1 ] && BEAM_M="32"
for m in $BEAM_M; do
  for integral in integrated:eq4 one-sample:eq5; do
    measure "$B" live "$FOG" --light 0,0,1 --inscatter $FOG_CAM --rays $m --beam-integral ${integral%%:*} -o "$W/inscatter.exr"
    row "fog,inscatter,beams-${integral#*:},$m,$WALL,$CPU,$PEAK,,,$(fog_row "$W/inscatter.exr")"
    [ -n "$POOLS" ] || continue
    measure "$B" live "$POOL" --light $POOL_LIGHT --inscatter $POOL_CAM --rays $m --reach 3 --beam-integral ${integral%%:*} -o "$W/inscatter.exr"
    row "pool,inscatter,beams-${integral#*:},$m,$WALL,$CPU,$PEAK,,,$(pool_row "$W/inscatter.exr")"
  done
done
for p in $FOG_REFERENCE; do
  measure "$B" reference "$FOG" --light 0,0,1 --inscatter $FOG_CAM --photons $p --quiet -o "$W/inscatter.exr"
  row "fog,inscatter,reference,$p,$WALL,$CPU,$PEAK,,,$(fog_row "$W/inscatter.exr")"
  [ -n "$POOLS" ] || continue
  measure "$B" reference "$POOL" --light $POOL_LIGHT --inscatter $POOL_CAM --photons $p --reach 3 --quiet -o "$W/inscatter.exr"
  row "pool,inscatter,reference,$p,$WALL,$CPU,$PEAK,,,$(pool_row "$W/inscatter.exr")"
done

# --- Plots ----------------------------------------------------------------------------------------
plot() {  # name filter-awk x y title
  { head -1 "$CSV"; awk -F, "NR > 1 && $2" "$CSV"; } > "$W/$1.csv"
  "$B" plot "$W/$1.csv" -x "$3" -y "$4" --series scene variant --title "$5" -o "$OUT/$1.png"
}
plot bake '$2 == "bake"' wall_s rel_l1 "bake: rel. L1 against truth vs bake seconds (photons along each curve)"
plot lookup_speed '$2 == "lookup" && $10 != ""' rate_per_s rel_l1 "lookup: rel. L1 vs lookups per second (1 thread; representations along each curve)"
plot lookup_bytes '$2 == "lookup" && $10 != ""' bytes rel_l1 "lookup: rel. L1 vs bytes per light sample"
plot live '$2 == "live"' wall_s rel_l1 "live: rel. L1 vs seconds per frame (rays along each curve)"
plot reference '$2 == "reference"' wall_s rel_l1 "reference: rel. L1 vs seconds (photons along each curve)"
plot wavefront_bytes '$2 == "wavefront"' bytes rel_l1 "wavefront: rel. L1 vs bytes per light sample (light levels along each curve)"
plot inscatter '$2 == "inscatter"' wall_s rel_l1 "in-scattering: rel. L1 vs seconds (baked: bake; beams: a frame; reference: photons)"
echo "[sweep] wrote $CSV and $OUT/{bake,lookup_speed,lookup_bytes,live,reference,wavefront_bytes,inscatter}.png on $(nproc) cores: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
