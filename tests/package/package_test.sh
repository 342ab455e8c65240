#!/usr/bin/env bash
# ctest package.install: the runtime as an engine team takes it (issue 12 "Package").
#   package_test.sh SOURCE_DIR WORK_DIR ASSET CAUSTICA_CLI
# For the static and the shared library in turn:
#  1. configure Caustica with every part but the runtime off, and check that nothing but GLM and zstd was
#     looked for (no cache entry of another package: a runtime-only configure must not need them);
#  2. build it and `cmake --install` it into a prefix of its own: the public headers alone, each of
#     which compiles by itself against the installed tree;
#  3. shared: the library's dynamic symbols are the C API's and nothing else;
#  4. configure and build tests/package (a C and a C++ project) against the prefix with
#     find_package(caustica 0.1), run each consumer on ASSET and require the very bytes that
#     `caustica query` prints for the same points (the same code, compiler and flags: any
#     difference is a packaging fault, so no tolerance);
#  5. find_package(caustica 0.2) is refused (0.x: a minor version may change the API).
set -euo pipefail
src=$1 work=$2 asset=$3 cli=$4
light="0.3030 0.5051 0.8081"
mkdir -p "$work"
fail() { echo "package test: $*" >&2; exit 1; }

# Receiver points inside the volume (radius 3 around the unit ball), unit normals.
points=$work/points.txt
: > "$points"
for z in -2.5 -1.9 -1.3 0.0 1.4; do
  for x in -0.4 0.0 0.35; do
    echo "$x 0.1 $z 0 0 1" >> "$points"
    echo "$x $z 0.2 0 1 0" >> "$points"
    echo "$z $x -0.3 1 0 0" >> "$points"
  done
done
"$cli" query "$asset" --light "${light// /,}" < "$points" > "$work/expected.txt"
grep -qv '^0 0 0$' "$work/expected.txt" || fail "every expected value is zero: the points miss the caustic"

for kind in static shared; do
  b=$work/$kind/build prefix=$work/$kind/prefix c=$work/$kind/consumer
  rm -rf "$work/$kind"
  shared=OFF
  [ $kind = shared ] && shared=ON
  cmake -S "$src" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=$shared -DCAUSTICA_BUILD_BAKER=OFF \
    -DCAUSTICA_BUILD_LIVE=OFF -DCAUSTICA_BUILD_TOOLS=OFF -DCAUSTICA_BUILD_TESTS=OFF > "$work/$kind.configure.log" \
    || fail "$kind: runtime-only configure failed (log: $work/$kind.configure.log)"
  others=$(grep -E '^[A-Za-z0-9_]+:(PATH|FILEPATH)=' "$b/CMakeCache.txt" | grep -vE '^(CMAKE_|glm_DIR|zstd_DIR|CCACHE_PROGRAM)' || true)
  [ -z "$others" ] || fail "$kind: a runtime-only configure looked for more than GLM and zstd: $others"
  cmake --build "$b" -j 2 > "$work/$kind.build.log" || fail "$kind: build failed (log: $work/$kind.build.log)"
  cmake --install "$b" --prefix "$prefix" > /dev/null
  # The public headers only (runtime/CMakeLists.txt), each complete alone against the installed tree.
  for internal in caustica/format/asset_writer.h caustica/format/asset_reader.h caustica/internal/asset_view.h caustica/rotation.h \
                  caustica/ray_grid_walk.h caustica/wavefront_blend.h; do
    [ ! -e "$prefix/include/$internal" ] || fail "$kind: the internal header $internal is installed"
  done
  for h in $(cd "$prefix/include" && find . -name '*.h' | sed 's|^\./||'); do
    echo "#include \"$h\"" | c++ -std=c++17 -fsyntax-only -x c++ -I"$prefix/include" - 2> "$work/$kind.header.log" \
      || { cat "$work/$kind.header.log" >&2; fail "$kind: the installed $h does not compile alone"; }
  done
  lib=$(find "$prefix" -name "libcaustica_runtime.$([ $kind = shared ] && echo 'so' || echo 'a')" | head -1)
  [ -n "$lib" ] || fail "$kind: no library installed"
  if [ $kind = shared ]; then
    exported=$(nm -D --defined-only "$lib" | awk '{print $3}' | grep -v '^caustica_' || true)
    [ -z "$exported" ] || fail "shared: symbols other than the C API exported: $(echo "$exported" | head -5 | tr '\n' ' ')"
    nm -D --defined-only "$lib" | grep -q ' caustica_lookup$' || fail "shared: caustica_lookup not exported"
  fi
  cmake -S "$src/tests/package" -B "$c" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
    > "$work/$kind.consumer.log" || fail "$kind: the consumer's find_package failed (log: $work/$kind.consumer.log)"
  cmake --build "$c" > "$work/$kind.consumer_build.log" || fail "$kind: the consumer's build failed (log: $work/$kind.consumer_build.log)"
  for exe in "$c"/consumer_c "$c"/consumer_c_from_cpp "$c"/consumer_cpp; do
    [ -x "$exe" ] || { [ $kind = shared ] && [ "$(basename "$exe")" = consumer_cpp ] && continue; fail "$kind: $exe not built"; }
    "$exe" "$asset" $light < "$points" > "$work/$kind.$(basename "$exe").txt" 2> /dev/null || fail "$kind: $exe failed"
    cmp -s "$work/expected.txt" "$work/$kind.$(basename "$exe").txt" || fail "$kind: $(basename "$exe") differs from caustica query"
  done
  if cmake -S "$src/tests/package" -B "$c-0.2" -DCAUSTICA_WANT=0.2 -DCMAKE_PREFIX_PATH="$prefix" > /dev/null 2>&1; then
    fail "$kind: find_package(caustica 0.2) accepted version 0.1"
  fi
  echo "package test: $kind ok ($(wc -l < "$points") points equal to caustica query)"
done
