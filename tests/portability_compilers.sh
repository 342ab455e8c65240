#!/usr/bin/env bash
# ctest portability.compilers: what a game engine links (runtime/, formats/) builds warning-free
# under the strictest warnings, as errors (CMakeLists.txt caustica_strict_warnings), with each
# compiler an engine team may use here: GCC and Clang.
#   portability_compilers.sh SOURCE_DIR WORK_DIR
#  1. a runtime-only configure with Clang, and the runtime library built (every runtime and formats
#     source under -Werror);
#  2. every header under runtime/include and formats/include compiled alone, by g++ and by clang++,
#     under the same warnings: a header must include what it uses, and header-only code (templates,
#     inline functions no source of the library instantiates) is checked too.
# Exit 77 (skipped) when clang++ is missing; ./run.sh test installs it.
set -euo pipefail
src=$1 work=$2
command -v clang++ > /dev/null || { echo "portability: clang++ not installed (./run.sh test installs Debian's clang)"; exit 77; }
mkdir -p "$work"
fail() { echo "portability: $*" >&2; exit 1; }

b=$work/clang-runtime
if [ ! -f "$b/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S "$src" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCAUSTICA_BUILD_BAKER=OFF \
    -DCAUSTICA_BUILD_LIVE=OFF -DCAUSTICA_BUILD_TOOLS=OFF -DCAUSTICA_BUILD_TESTS=OFF > "$work/clang.configure.log" 2>&1 \
    || fail "clang: runtime-only configure failed (log: $work/clang.configure.log)"
fi
cmake --build "$b" -j 2 > "$work/clang.build.log" 2>&1 || { tail -30 "$work/clang.build.log" >&2; fail "clang: the runtime does not build warning-free"; }

flags=(-std=c++17 -fsyntax-only -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wdouble-promotion
       -Wold-style-cast -Werror -I"$src/runtime/include" -I"$src/formats/include" -I"$b/runtime/include")
headers=0
for h in $(cd "$src" && find runtime/include formats/include -name '*.h' | sort); do
  inc=${h#runtime/include/}
  inc=${inc#formats/include/}
  for cxx in g++ clang++; do
    echo "#include \"$inc\"" | $cxx "${flags[@]}" -x c++ - 2> "$work/header.log" || { cat "$work/header.log" >&2; fail "$cxx: $h alone"; }
  done
  headers=$((headers + 1))
done
echo "portability: the runtime builds with clang, and $headers headers compile alone with g++ and clang++"
