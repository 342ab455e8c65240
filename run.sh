#!/usr/bin/env bash
# Caustica set-up and entry points. On a fresh Debian 12 machine (as root, or with sudo):
#   ./run.sh demo    install what is missing, configure, build, bake the bunny, say where the output is
#   ./run.sh test    the same set-up, then every test (ctest); --sanitize: all of them under
#                    AddressSanitizer and UBSan (build-sanitize/); --tsan: the runtime under
#                    ThreadSanitizer, its stress test on assets of every kind (build-tsan/)
#   ./run.sh build   set-up and build only
#   ./run.sh fuzz [seconds]   libFuzzer (clang, ASan, UBSan) on the asset reader and the scene
#                    parser, each for `seconds` (default 60); crash inputs land in tests/regression/,
#                    inputs that add coverage in tests/fuzz_corpus/ (commit both)
#   ./run.sh bench   the run-time-against-error sweep: out/bench/*.csv and *.png (see bench/sweep.sh)
#   ./run.sh viewer  the real-time viewer (samples/viewer) on the glass ball; headless under Xvfb
#                    without a display
#   ./run.sh cluster-test   a single-node Slurm started here (munge, slurmctld, slurmd, in a
#                    temporary folder, stopped afterwards) bakes a sample scene in 4 shards through
#                    deploy/slurm/submit.sh; the asset must equal a local bake (ctest runs it too)
# Idempotent: with nothing changed, a second run only checks and takes seconds.
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$(pwd)
BUILD_DIR=${CAUSTICA_BUILD_DIR:-$ROOT/build}
JOBS=${CAUSTICA_JOBS:-2}

DEBIAN_PACKAGES=(
  cmake ninja-build ccache g++ clang pkg-config
  libembree-dev libtbb-dev libglm-dev libzstd-dev
  libopenvdb-dev libboost-iostreams-dev
  libopenimageio-dev openimageio-tools libopencv-core-dev libopenexr-dev libimath-dev
  libcli11-dev nlohmann-json3-dev libspdlog-dev libassimp-dev
  libgtest-dev libbenchmark-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
  mesa-vulkan-drivers libvulkan-dev glslc libglfw3-dev xvfb xauth
  fonts-dejavu-core bc time
  assimp-testmodels
  slurmctld slurmd slurm-client munge
)

log() { printf '[run.sh] %s\n' "$*"; }

install_packages() {
  local missing=()
  for p in "${DEBIAN_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then missing+=(nodejs npm); fi
  [ ${#missing[@]} -eq 0 ] && return 0
  log "installing: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The Stanford bunny comes from the npm package `bunny`; convert it to OBJ once (not committed).
fetch_bunny() {
  local obj=$ROOT/samples/meshes/bunny.obj
  [ -s "$obj" ] && return 0
  log "fetching the Stanford bunny (npm package bunny) and converting it to OBJ"
  local dir=$BUILD_DIR/_npm
  mkdir -p "$dir"
  (cd "$dir" && rm -rf package && npm pack --silent bunny@1.0.1 >/dev/null && tar xzf bunny-1.0.1.tgz)
  node "$ROOT/samples/tools/bunny_to_obj.js" "$dir/package" "$obj.tmp"
  mv "$obj.tmp" "$obj"
}

configure_and_build() {
  local extra=()
  if [ "${SANITIZE:-0}" = 1 ]; then BUILD_DIR=$ROOT/build-sanitize; extra+=(-DCAUSTICA_SANITIZE=ON); fi
  if [ ! -f "$BUILD_DIR/build.ninja" ]; then
    log "configuring $BUILD_DIR"
    cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "${extra[@]}" >/dev/null
  fi
  log "building"
  cmake --build "$BUILD_DIR" -j "$JOBS" -- -k 0 | grep -vE '^\[[0-9]+/[0-9]+\] ' || true
  cmake --build "$BUILD_DIR" -j "$JOBS" >/dev/null   # fails loudly if the build is broken
}

setup() {
  install_packages
  fetch_bunny
  configure_and_build
}

cmd=${1:-demo}
shift || true
case "$cmd" in
  build) setup ;;
  test)
    tsan=0
    for a in "$@"; do
      case "$a" in
        --sanitize) export SANITIZE=1 ;;
        --tsan) tsan=1 ;;
        *) echo "usage: ./run.sh test [--sanitize | --tsan]" >&2; exit 2 ;;
      esac
    done
    if [ $tsan = 1 ] && [ "${SANITIZE:-0}" = 1 ]; then
      echo "./run.sh test: --tsan and --sanitize are two builds (ThreadSanitizer cannot run beside AddressSanitizer); give one" >&2
      exit 2
    fi
    setup
    if [ $tsan = 1 ]; then
      # The runtime and its stress test under ThreadSanitizer (CMakeLists.txt CAUSTICA_TSAN), on
      # assets of every kind baked by the ordinary build's tool.
      tsan_dir=$ROOT/build-tsan
      if [ ! -f "$tsan_dir/build.ninja" ]; then
        log "configuring $tsan_dir (the runtime with -fsanitize=thread)"
        cmake -S "$ROOT" -B "$tsan_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCAUSTICA_TSAN=ON -DCAUSTICA_BUILD_BAKER=OFF \
          -DCAUSTICA_BUILD_LIVE=OFF -DCAUSTICA_BUILD_TOOLS=OFF -DCAUSTICA_BUILD_TESTS=OFF >/dev/null
      fi
      cmake --build "$tsan_dir" -j "$JOBS" --target runtime_stress >/dev/null
      assets=()
      for kind in sphere vdb shells wavefront compact sh; do
        "$BUILD_DIR/bin/caustica" bake "$ROOT/tests/data/tiny_$kind.json" -o "$tsan_dir/tiny_$kind.caustic" --quiet >/dev/null
        assets+=("$tsan_dir/tiny_$kind.caustic")
      done
      log "the runtime under ThreadSanitizer: $tsan_dir/bin/runtime_stress"
      TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$tsan_dir/bin/runtime_stress" "${assets[@]}"
    else
      ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    fi
    ;;
  demo)
    setup
    out=$ROOT/out/demo
    mkdir -p "$out"
    bin=$BUILD_DIR/bin/caustica
    light=-1,1.1,-0.7                               # towards the light, y up
    floor=(--plane 0,0,0.04,0,1,0 --up 0,0,-1 --extent 12 --res 160)   # the floor under the bunny
    log "baking samples/glass_bunny_wavefront.json (wavefront light samples: the exit rays, level 2) and"
    log "samples/glass_bunny.json (a 64^3 grid volume, level 1, at quick quality: 2e5 photons per light sample)"
    "$bin" bake samples/glass_bunny_wavefront.json -o "$out/glass_bunny_wavefront.caustic"
    "$bin" info "$out/glass_bunny_wavefront.caustic"
    "$bin" bake samples/glass_bunny.json -o "$out/glass_bunny.caustic" --photons 200000 --quiet
    log "runtime lookups on the floor (wavefront: exact pixel means; grid: 16 lookups a pixel), the brute-force reference"
    "$bin" render "$out/glass_bunny_wavefront.caustic" --light $light "${floor[@]}" -o "$out/bunny_wavefront.exr"
    "$bin" render "$out/glass_bunny.caustic" --light $light "${floor[@]}" --spp 16 -o "$out/bunny_render.exr"
    "$bin" reference samples/glass_bunny.json --light $light "${floor[@]}" --photons 4000000 -o "$out/bunny_reference.exr" --quiet
    log "wavefront against the reference, then the grid volume against it"
    "$bin" compare "$out/bunny_wavefront.exr" "$out/bunny_reference.exr" --panel "$out/bunny_render.exr" \
        -o "$out/bunny_wavefront_volume_reference.png"
    "$bin" compare "$out/bunny_render.exr" "$out/bunny_reference.exr" -o "$out/bunny_render_reference_error.png"
    "$bin" view samples/glass_bunny.json "$out/glass_bunny.caustic" --light $light -o "$out/bunny_view.png"
    "$bin" view samples/glass_bunny_wavefront.json "$out/glass_bunny_wavefront.caustic" --light $light -o "$out/bunny_view_wavefront.png"
    log "baking samples/glass_sphere.json"
    "$bin" bake samples/glass_sphere.json -o "$out/glass_sphere.caustic" --photons 400000 --quiet
    "$bin" view samples/glass_sphere.json "$out/glass_sphere.caustic" --light $light -o "$out/sphere_view.png"
    log "baking samples/glass_sphere_vdb.json (sparse, multiresolution) and exporting it to OpenVDB"
    "$bin" bake samples/glass_sphere_vdb.json -o "$out/glass_sphere_vdb.caustic" --quiet
    "$bin" export "$out/glass_sphere_vdb.caustic" -o "$out/glass_sphere_vdb.vdb" --slices "$out/vdb_slices"
    log "volume caustics: the glass ball in fog (samples/glass_ball_fog.json), seen from the side"
    fog=samples/glass_ball_fog.json fogm='{"scattering": 0.05, "absorption": 0.01, "g": 0.3}'
    fogcam=(--camera 4.5,0.6,-2.2,0,0,-2.4,50 --res 129)
    "$bin" bake "$fog" -o "$out/glass_ball_fog.caustic" --quiet
    "$bin" render "$out/glass_ball_fog.caustic" --light 0,0,1 --inscatter "${fogcam[@]}" --medium "$fogm" -o "$out/fog_baked.exr"
    "$bin" live "$fog" --light 0,0,1 --inscatter "${fogcam[@]}" --rays 128 -o "$out/fog_beams.exr"
    "$bin" reference "$fog" --light 0,0,1 --inscatter "${fogcam[@]}" --photons 2000000 --quiet -o "$out/fog_reference.exr"
    log "baked fluence | beams (eq. 4) against the reference, then each against the closed form along a view row"
    "$bin" compare "$out/fog_baked.exr" "$out/fog_reference.exr" --panel "$out/fog_beams.exr" -o "$out/fog_baked_beams_reference.png"
    "$bin" compare "$out/fog_beams.exr" "$out/fog_reference.exr"
    rowcam=(--camera 4,0,-2.75,0,0,-2.75,24 --res 65)
    "$bin" reference "$fog" --light 0,0,1 --inscatter "${rowcam[@]}" --closed-form -o "$out/fog_row_closed.exr"
    "$bin" render "$out/glass_ball_fog.caustic" --light 0,0,1 --inscatter "${rowcam[@]}" --medium "$fogm" -o "$out/fog_row_baked.exr"
    "$bin" live "$fog" --light 0,0,1 --inscatter "${rowcam[@]}" --rays 128 -o "$out/fog_row_beams.exr"
    "$bin" compare "$out/fog_row_baked.exr" "$out/fog_row_closed.exr" --row 32
    "$bin" compare "$out/fog_row_beams.exr" "$out/fog_row_closed.exr" --row 32
    log "the water pool (samples/water_surface.json, a free-form surface): light shafts from under water at t = 0 and"
    log "t = 1 s (live beams), the reference at t = 0, and the pool floor's caustic (live against the reference)"
    pool=samples/water_surface.json poolcam=(--camera 3.5,-0.9,0.5,0,-0.9,0,60 --res 128) sun=0.2,1,0.1
    "$bin" live "$pool" --light $sun --inscatter "${poolcam[@]}" --rays 128 --reach 3 -o "$out/pool_shafts_t0.exr"
    "$bin" live "$pool" --light $sun --inscatter "${poolcam[@]}" --rays 128 --reach 3 --time 1 -o "$out/pool_shafts_t1.exr"
    "$bin" reference "$pool" --light $sun --inscatter "${poolcam[@]}" --photons 2000000 --reach 3 --quiet -o "$out/pool_shafts_reference.exr"
    "$bin" compare "$out/pool_shafts_t0.exr" "$out/pool_shafts_reference.exr" --block 2 --panel "$out/pool_shafts_t1.exr" \
        -o "$out/pool_shafts.png"
    poolfloor=(--plane 0,-1.501,0,0,1,0 --up 0,0,-1 --extent 2 --res 160)
    "$bin" live "$pool" --light $sun "${poolfloor[@]}" --rays 256 -o "$out/pool_floor_live.exr"
    "$bin" reference "$pool" --light $sun "${poolfloor[@]}" --photons 2000000 --quiet -o "$out/pool_floor_reference.exr"
    "$bin" compare "$out/pool_floor_live.exr" "$out/pool_floor_reference.exr" --block 4 -o "$out/pool_floor.png"
    log "what a player sees (caustica view): the pool from under water and the ball in fog, baked | beams | reference,"
    log "each caustic layer's error against the reference's"
    "$bin" bake "$pool" -o "$out/water_surface.caustic" --quiet
    "$bin" view "$pool" "$out/water_surface.caustic" --light 0,1,1.618 --camera 1.9,-0.7,1.9,-0.6,-1.25,-0.6,75 --width 256 \
        --method baked,beams,reference --rays 128 --photons 2000000 --reach 3 --exposure 6 --block 4 -o "$out/pool_view.png"
    "$bin" view "$fog" "$out/glass_ball_fog.caustic" --light 0,0.35,1 --camera 5,1.2,-0.5,0,-0.3,-2.2,45 --width 256 \
        --method baked,beams,reference --rays 128 --photons 2000000 --exposure 20 --block 4 -o "$out/fog_view.png"
    log "baked shafts that keep the cone: the ball baked as a wavefront (samples/glass_ball_fog_wavefront.json), baked | reference"
    "$bin" bake samples/glass_ball_fog_wavefront.json -o "$out/glass_ball_fog_wavefront.caustic" --quiet
    "$bin" view "$fog" "$out/glass_ball_fog_wavefront.caustic" --light 0,0.35,1 --camera 5,1.2,-0.5,0,-0.3,-2.2,45 --width 256 \
        --method baked,reference --photons 2000000 --exposure 20 --block 4 -o "$out/fog_view_wavefront.png"
    log "pictures: $out/fog_baked_beams_reference.png (baked | beams | reference | error), $out/pool_shafts.png"
    log "          (beams t = 0 | t = 1 | reference | error), $out/pool_floor.png, $out/pool_view.png, $out/fog_view.png,"
    log "          $out/fog_view_wavefront.png (the wavefront's baked shafts | reference)"
    log "pictures: $out/bunny_wavefront_volume_reference.png (wavefront | grid volume | reference | the"
    log "          wavefront's signed error), $out/bunny_render_reference_error.png (grid | reference | error),"
    log "          $out/bunny_view_wavefront.png and bunny_view.png (what a player sees: wavefront, grid),"
    log "          $out/sphere_view.png, $out/glass_sphere_vdb.vdb"
    ;;
  fuzz)
    seconds=${1:-60}
    install_packages
    fuzz_dir=$ROOT/build-fuzz
    if [ ! -f "$fuzz_dir/build.ninja" ]; then
      log "configuring $fuzz_dir (clang, -fsanitize=fuzzer,address,undefined)"
      CC=clang CXX=clang++ cmake -S "$ROOT" -B "$fuzz_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCAUSTICA_FUZZ=ON >/dev/null
    fi
    cmake --build "$fuzz_dir" -j "$JOBS" --target fuzz_asset_reader fuzz_scene_parser fuzz_gltf_scene >/dev/null
    # CAUSTICA_FUZZ_SMOKE=1 (ctest run_sh.fuzz_smoke): everything under out/fuzz-smoke, the corpus
    # and tests/regression left as they are.
    smoke=${CAUSTICA_FUZZ_SMOKE:-0}
    for t in asset_reader scene_parser gltf_scene; do
      work=$ROOT/out/fuzz/$t seeds=$ROOT/tests/fuzz_corpus/$t crashes=$ROOT/tests/regression/$t
      [ "$smoke" = 1 ] && work=$ROOT/out/fuzz-smoke/$t crashes=$ROOT/out/fuzz-smoke/crashes/$t && rm -rf "$work" "$crashes"
      mkdir -p "$work" "$crashes"
      log "fuzzing $t for $seconds s (corpus $seeds, new inputs $work, crash inputs $crashes)"
      # New inputs go to out/fuzz/<target>; a crash input is written into tests/regression/<target>
      # as crash-<sha1>, where ctest replays it from then on (rename it after the fix, e.g.
      # fixed-number-overflow.json, so that this command reports only new ones).
      "$fuzz_dir/bin/fuzz_$t" "$work" "$seeds" -max_total_time="$seconds" -max_len=65536 \
          -artifact_prefix="$crashes/" -print_final_stats=1 2>&1 | grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss|==[0-9]+==ERROR|SUMMARY)' || true
      # Keep the inputs that add coverage in the corpus (minimised): commit them.
      [ "$smoke" = 1 ] || "$fuzz_dir/bin/fuzz_$t" -merge=1 "$seeds" "$work" >/dev/null 2>&1 || true
      if ls "$crashes"/crash-* >/dev/null 2>&1; then log "CRASH inputs in $crashes: $(ls "$crashes"/crash-* | xargs -n1 basename | tr '\n' ' ')"; fi
    done
    if [ "$smoke" = 1 ]; then ! ls "$ROOT"/out/fuzz-smoke/crashes/*/crash-* >/dev/null 2>&1; else ! ls "$ROOT"/tests/regression/*/crash-* >/dev/null 2>&1; fi
    ;;
  bench)
    setup
    CAUSTICA_BUILD_DIR=$BUILD_DIR bash "$ROOT/bench/sweep.sh" "$@"
    ;;
  viewer)
    # The real-time viewer on the glass ball (a 48^3 grid, 42 light samples), the light orbiting;
    # in a window where there is a display, else headless under Xvfb for 120 frames and a picture.
    setup
    out=$ROOT/out/viewer
    mkdir -p "$out"
    [ -s "$out/glass_sphere_viewer.caustic" ] || "$BUILD_DIR/bin/caustica" bake samples/glass_sphere_viewer.json -o "$out/glass_sphere_viewer.caustic" --quiet
    viewer=("$BUILD_DIR/bin/caustica-viewer" samples/glass_sphere_viewer.json "$out/glass_sphere_viewer.caustic" --light -0.5,0.55,-0.7 "$@")
    if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
      "${viewer[@]}"
    else
      log "no display: 120 frames under Xvfb, the last one in $out/viewer.png"
      xvfb-run -a -s "-screen 0 1280x1024x24" "${viewer[@]}" --frames 120 --orbit 0.5 --screenshot "$out/viewer.png"
    fi
    ;;
  cluster-test)
    setup
    bash "$ROOT/deploy/slurm/cluster_test.sh" "$BUILD_DIR/bin/caustica"
    ;;
  *) echo "usage: ./run.sh demo|test [--sanitize|--tsan]|build|fuzz [seconds]|bench|viewer [viewer options]|cluster-test" >&2; exit 2 ;;
esac
