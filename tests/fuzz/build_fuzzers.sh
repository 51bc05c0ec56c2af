#!/usr/bin/env bash
# Builds the libFuzzer targets (glTF, GLB, BVH) with clang, ASan and UBSan,
# and optionally runs each for a fixed time on a seed corpus from tests/data.
#
#   tests/fuzz/build_fuzzers.sh [OUT_DIR]            build into OUT_DIR (default build/fuzz)
#   tests/fuzz/build_fuzzers.sh OUT_DIR run SECONDS  build, then run each target SECONDS
#
# A crash leaves crash-<sha> in OUT_DIR/runs/<target>/; copy it into
# tests/data/invalid/kinevo/ (or tests/data/bvh/) and add a regression test.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:-$root/build/fuzz}"
mkdir -p "$out"
CXX="${CXX:-clang++}"
flags=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -DGLM_FORCE_RADIANS -DGLM_ENABLE_EXPERIMENTAL -I"$root")
# The importers and what they use of core (no threads, no project code beyond ReadFile).
core_sources=(
  "$root"/core/io/gltf/*.cpp "$root"/core/io/bvh/*.cpp
  "$root"/core/math/euler.cpp "$root"/core/math/transform.cpp "$root"/core/skeleton/skeleton.cpp
  "$root"/core/curve/curve.cpp "$root"/core/curve/easing.cpp "$root"/core/clip/clip.cpp
  "$root"/core/project/project_io.cpp "$root"/core/project/project.cpp "$root"/core/scene/scene.cpp
  "$root"/core/timeline/timeline.cpp)
# Compile the shared sources once into objects (without the fuzzer main).
objs=()
for src in "${core_sources[@]}"; do
  obj="$out/obj/$(echo "${src#$root/}" | tr '/' '_').o"
  mkdir -p "$out/obj"
  if [[ ! -f "$obj" || "$src" -nt "$obj" ]]; then
    "$CXX" "${flags[@]/-fsanitize=fuzzer,address,undefined/-fsanitize=fuzzer-no-link,address,undefined}" -c "$src" -o "$obj"
  fi
  objs+=("$obj")
done
for target in gltf_fuzz glb_fuzz bvh_fuzz; do
  "$CXX" "${flags[@]}" "$root/tests/fuzz/$target.cpp" "${objs[@]}" -lpthread -o "$out/$target"
done
echo "built: $out/gltf_fuzz $out/glb_fuzz $out/bvh_fuzz"

if [[ "${2:-}" == run ]]; then
  seconds="${3:-60}"
  declare -A seeds=(
    [gltf_fuzz]="$root/tests/data/invalid/gltf-validator/data"
    [glb_fuzz]="$root/tests/data/gltf"
    [bvh_fuzz]="$root/tests/data/bvh")
  for target in gltf_fuzz glb_fuzz bvh_fuzz; do
    mkdir -p "$out/runs/$target/corpus"
    (cd "$out/runs/$target" && "$out/$target" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
       -max_len=1048576 corpus "${seeds[$target]}")
  done
fi
