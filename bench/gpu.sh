#!/usr/bin/env bash
# Builds Caustica and runs the live-mode benchmark on a machine with an NVIDIA GPU, in one go:
#   bench/gpu.sh [SCENE.json ...]
# Prints one JSON line per device and ray count (bench live). The Vulkan path needs the Vulkan
# loader (libvulkan1) and NVIDIA's ICD; where the machine lacks the loader, unpack Debian's
# libvulkan1 .deb first (see the device notes) and, if no driver is found, point
# VK_DRIVER_FILES at nvidia_icd.json.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${CAUSTICA_BUILD_DIR:-build}
if [ ! -x "$BUILD/bin/caustica" ]; then
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD" -j "$(nproc)" --target caustica
fi
[ -s samples/meshes/bunny.obj ] || ./run.sh build >/dev/null
command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version --format=csv,noheader || true
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(samples/glass_bunny.json samples/glass_sphere.json)
for scene in "${scenes[@]}"; do
  "$BUILD/bin/caustica" bench live "$scene" --rays 128 256 512 1024 --device vulkan cpu --repeats 9
done
