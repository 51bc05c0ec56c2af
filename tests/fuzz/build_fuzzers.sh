#!/usr/bin/env bash
# Builds the libFuzzer targets (glTF, GLB, BVH, project files) with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer. tests/fuzz/run_fuzzers.sh
# builds them with this script and runs each for a fixed time.
#
#   tests/fuzz/build_fuzzers.sh [OUT_DIR]   build into OUT_DIR (default build/fuzz)
#
# JOBS (default: nproc) sources compile in parallel. An object is rebuilt when
# its source or any core header is newer than it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:-$root/build/fuzz}"
jobs="${JOBS:-$(nproc)}"
mkdir -p "$out/obj"
export FUZZ_CXX="${CXX:-clang++}"
export FUZZ_FLAGS="-std=c++20 -O1 -g -fno-sanitize-recover=undefined -DGLM_FORCE_RADIANS -DGLM_ENABLE_EXPERIMENTAL -I$root"
# The importers and what they use of core (no threads, no project code beyond
# the project file format).
core_sources=(
  "$root"/core/io/gltf/*.cpp "$root"/core/io/bvh/*.cpp
  "$root"/core/base/atomic_file.cpp "$root"/core/base/json_reader.cpp "$root"/core/base/unique_name.cpp
  "$root"/core/math/euler.cpp "$root"/core/math/transform.cpp
  "$root"/core/skeleton/skeleton.cpp "$root"/core/skeleton/skeleton_builder.cpp
  "$root"/core/curve/curve.cpp "$root"/core/curve/easing.cpp "$root"/core/clip/clip.cpp
  "$root"/core/project/*.cpp "$root"/core/scene/scene.cpp
  "$root"/core/timeline/timeline.cpp)
targets=(gltf_fuzz glb_fuzz bvh_fuzz project_fuzz)

# The newest core header: a change to one rebuilds every object.
newest_header="$(find "$root/core" -name '*.h' -printf '%T@ %p\n' | sort -n | tail -1 | cut -d' ' -f2-)"
todo=()
objs=()
for src in "${core_sources[@]}"; do
  obj="$out/obj/$(echo "${src#"$root"/}" | tr '/' '_').o"
  objs+=("$obj")
  if [[ ! -f "$obj" || "$src" -nt "$obj" || "$newest_header" -nt "$obj" ]]; then todo+=("$src" "$obj"); fi
done
# Shared sources: instrumented for coverage, without libFuzzer's main.
compile() {  # compile SRC OBJ
  # shellcheck disable=SC2086
  "$FUZZ_CXX" $FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -c "$1" -o "$2.tmp" && mv "$2.tmp" "$2"
}
export -f compile
if ((${#todo[@]})); then
  # shellcheck disable=SC2016  # $0 and $1 expand in the bash that xargs starts
  printf '%s\0' "${todo[@]}" | xargs -0 -n 2 -P "$jobs" bash -c 'compile "$0" "$1"'
fi
# Each target: its own source (with libFuzzer's main) and the shared objects.
pids=()
for target in "${targets[@]}"; do
  # shellcheck disable=SC2086
  ( "$FUZZ_CXX" $FUZZ_FLAGS -fsanitize=fuzzer,address,undefined "$root/tests/fuzz/$target.cpp" "${objs[@]}" \
      -lpthread -o "$out/$target.tmp" && mv "$out/$target.tmp" "$out/$target" ) &
  pids+=($!)
  if ((${#pids[@]} >= jobs)); then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
for pid in "${pids[@]}"; do wait "$pid"; done
echo "built: ${targets[*]/#/$out/}"
