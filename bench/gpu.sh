#!/usr/bin/env bash
# Builds Caustica and runs the GPU benchmarks on a machine with an NVIDIA GPU, in one go:
#   bench/gpu.sh [SCENE.json ...]
# Prints one JSON line per device and ray count (bench live), the live volume caustics' frames
# (bench inscatter: fog and pool, per device, M and resolution; on Vulkan the beams drawn and
# computed, raster_vs_compute and raster_rel_l1 on the raster line), then the runtime's GPU lookups
# against the CPU's for a grid and a wavefront asset of the glass ball (bench lookup --gpu: for the
# wavefront asset the light map by the exact compute splat and rasterised, gpu_raster_vs_splat and
# gpu_light_map_raster_rel_l1 with exact coverage, _raster_sampled with 4 samples a pixel), then the viewer's frame and lookup-pass times (the wavefront ball
# through its light maps) (headless under Xvfb where there is no display). The Vulkan path needs the Vulkan
# loader (libvulkan1) and NVIDIA's ICD; where the machine lacks the loader, unpack Debian's
# libvulkan1 .deb first (see the device notes) and, if no driver is found, point
# VK_DRIVER_FILES at nvidia_icd.json.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${CAUSTICA_BUILD_DIR:-build}
if [ ! -x "$BUILD/bin/caustica" ]; then
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD" -j "$(nproc)" --target caustica
  cmake --build "$BUILD" -j "$(nproc)" --target caustica-viewer 2>/dev/null || echo "no viewer (GLFW missing): its frame times are skipped" >&2
fi
[ -s samples/meshes/bunny.obj ] || ./run.sh build >/dev/null
command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version --format=csv,noheader || true
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(samples/glass_bunny.json samples/glass_sphere.json)
for scene in "${scenes[@]}"; do
  "$BUILD/bin/caustica" bench live "$scene" --rays 128 256 512 1024 --device vulkan cpu --repeats 9
done
# Volume caustics: the live beams in the fog and the pool, Vulkan (the raster pass and the compute
# pass) against the CPU (bench inscatter).
"$BUILD/bin/caustica" bench inscatter samples/glass_ball_fog.json --light 0,0,1 --rays 128 256 --res 128 256 --device vulkan cpu --repeats 3
"$BUILD/bin/caustica" bench inscatter samples/water_surface.json --light 0,1,1.618 --rays 128 256 --res 128 256 --device vulkan cpu --repeats 3
# The runtime's lookup on the GPU (GLSL and HLSL) against one CPU thread, the same points.
out=${CAUSTICA_BENCH_OUT:-out/gpu}
mkdir -p "$out"
"$BUILD/bin/caustica" bake samples/glass_sphere_viewer.json -o "$out/ball_grid.caustic" --quiet
printf '%s\n' '{"caster": {"shape": {"type": "sphere", "radius": 1}, "material": {"type": "dielectric", "ior": 1.5}},' \
  ' "bake": {"lights": {"level": 1}, "fresnel": false, "symmetry": "none", "volume": {"type": "wavefront", "rays": 256}}}' \
  > "$out/ball_wavefront.json"
"$BUILD/bin/caustica" bake "$out/ball_wavefront.json" -o "$out/ball_wavefront.caustic" --quiet
for asset in "$out/ball_grid.caustic" "$out/ball_wavefront.caustic"; do
  "$BUILD/bin/caustica" bench lookup "$asset" --light 0.3030,0.5051,0.8081 --points 1048576 --repeats 5 --gpu
done
# The viewer: per-frame device time and the receivers' (lookup) pass, 640 x 480 and 1280 x 960.
[ -x "$BUILD/bin/caustica-viewer" ] || exit 0
[ -n "${DISPLAY:-}" ] || command -v xvfb-run >/dev/null || { echo "no display and no xvfb-run: viewer skipped" >&2; exit 0; }
run_viewer=("$BUILD/bin/caustica-viewer")
[ -n "${DISPLAY:-}" ] || run_viewer=(xvfb-run -a -s "-screen 0 1600x1200x24" "$BUILD/bin/caustica-viewer")
for width in 640 1280; do
  "${run_viewer[@]}" samples/glass_sphere_viewer.json "$out/ball_grid.caustic" --light -0.5,0.55,-0.7 --frames 60 \
    --width "$width" 2>/dev/null
  "${run_viewer[@]}" "$out/ball_wavefront.json" "$out/ball_wavefront.caustic" --light -0.5,0.55,-0.7 --frames 60 --orbit 0.5 \
    --width "$width" 2>/dev/null
done
