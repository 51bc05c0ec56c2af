#!/usr/bin/env bash
# Builds the libFuzzer targets (one per file format the project reads: glTF,
# GLB, BVH, FBX / Collada (Assimp), project files, joint maps, classifier models and datasets, MoGen
# memories, evolution documents, preferences) with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer. tests/fuzz/run_fuzzers.sh
# builds them with this script and runs each for a fixed time.
#
#   tests/fuzz/build_fuzzers.sh [OUT_DIR]   build into OUT_DIR (default build/fuzz)
#
# JOBS (default: nproc) sources compile in parallel. An object is rebuilt when
# its source or any header of the modules it reaches is newer than it; a
# target is relinked only when its source or an archive changed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:-$root/build/fuzz}"
jobs="${JOBS:-$(nproc)}"
mkdir -p "$out/obj"
# ccache, where there is one, keeps a second build of the same sources cheap.
export FUZZ_CXX="${CXX:-clang++}"
# Paths are hashed relative to the tree and without the working folder, so
# a fresh clone elsewhere (CI) hits what an earlier build put in the cache.
if command -v ccache > /dev/null; then
  FUZZ_CXX="ccache $FUZZ_CXX"
  export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1
fi
export FUZZ_FLAGS="-std=c++20 -O1 -g -fno-sanitize-recover=undefined -DGLM_FORCE_RADIANS -DGLM_ENABLE_EXPERIMENTAL -I$root"
# Every reader a target fuzzes and what it uses, as two archives: the
# linker takes from them only the objects a target needs, so one list serves
# every target. Listed by hand so that the fuzz build compiles only what the
# readers reach (a reader that gains a source file adds it here).
core_sources=(
  "$root"/core/io/gltf/{gltf_import,gltf_import_read,gltf_import_sampling,gltf_source}.cpp
  "$root"/core/io/gltf/{key_reduction,tiny_gltf_impl}.cpp
  "$root"/core/io/bvh/*.cpp "$root"/core/io/retarget/*.cpp
  "$root"/core/io/assimp/*.cpp "$root"/core/io/motion_file.cpp "$root"/core/io/import_worker.cpp
  "$root"/core/base/atomic_file.cpp "$root"/core/base/subprocess.cpp "$root"/core/base/base64.cpp "$root"/core/base/json_reader.cpp "$root"/core/base/unique_name.cpp
  "$root"/core/base/thread_pool.cpp "$root"/core/runtime/*.cpp "$root"/core/command/*.cpp
  "$root"/core/math/euler.cpp "$root"/core/math/transform.cpp
  "$root"/core/skeleton/skeleton.cpp "$root"/core/skeleton/skeleton_builder.cpp "$root"/core/skeleton/ik.cpp
  "$root"/core/skeleton/foot_skate.cpp
  "$root"/core/curve/curve.cpp "$root"/core/curve/easing.cpp "$root"/core/curve/curve_names.cpp
  "$root"/core/curve/modifier.cpp
  "$root"/core/curve/modifier_cursor.cpp
  "$root"/core/clip/clip.cpp "$root"/core/project/*.cpp "$root"/core/scene/scene.cpp
  "$root"/core/timeline/timeline.cpp)
# Classifier models and datasets, MoGen memories (learn/), the evolution
# document and the evolve config (session/, with the GA it sets up) and the preferences with
# their view options (ui/).
upper_sources=(
  "$root"/learn/classifier/*.cpp "$root"/learn/features/*.cpp "$root"/learn/io/*.cpp
  "$root"/learn/mlp/mlp.cpp "$root"/learn/mlp/training.cpp
  "$root"/learn/mogen/{generator,memory_file,pose_channels,segment_memory}.cpp
  "$root"/session/evolution/{evolution_document,evolve_setup,classifier_term,evolution_session}.cpp
  "$root"/evolve/*/*.cpp
  "$root"/ui/preferences.cpp "$root"/ui/view/view_options.cpp)
source "$root/tests/fuzz/targets.sh"
targets=("${fuzz_targets[@]}")
export FUZZ_FLAGS="$FUZZ_FLAGS $(pkg-config --cflags kissfft-float eigen3)"
# Assimp (libassimp-dev) is not instrumented: the targets fuzz Kinevo's
# handling of what it returns, and Assimp's own parsing as far as ASan sees it.
libs="$(pkg-config --libs kissfft-float) -lassimp -lpthread"

# The newest header of the reached modules: a change to one rebuilds every object.
newest_header="$(find "$root/core" "$root/learn" "$root/session" "$root/evolve" "$root/ui/preferences.h" "$root/ui/view/view_options.h" -name '*.h' \
  -printf '%T@ %p\n' | sort -n | tail -1 | cut -d' ' -f2-)"
todo=()
core_objs=()
upper_objs=()
for src in "${core_sources[@]}" "${upper_sources[@]}"; do
  obj="$out/obj/$(echo "${src#"$root"/}" | tr '/' '_').o"
  if [[ "$src" == "$root"/core/* ]]; then core_objs+=("$obj"); else upper_objs+=("$obj"); fi
  if [[ ! -f "$obj" || "$src" -nt "$obj" || "$newest_header" -nt "$obj" ]]; then todo+=("$src" "$obj"); fi
done
# Shared sources: instrumented for coverage, without libFuzzer's main.
compile() {  # compile SRC OBJ
  # shellcheck disable=SC2086
  $FUZZ_CXX $FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -c "$1" -o "$2.tmp" && mv "$2.tmp" "$2"
}
export -f compile
if ((${#todo[@]})); then
  # shellcheck disable=SC2016  # $0 and $1 expand in the bash that xargs starts
  printf '%s\0' "${todo[@]}" | xargs -0 -n 2 -P "$jobs" bash -c 'compile "$0" "$1"'
fi
# An archive is remade when an object of its list is newer (or the list
# changed); a target is relinked when it is older than its source or an
# archive, so a second build with nothing changed links nothing.
archive() {  # archive NAME OBJ...
  local lib="$out/$1" list="$out/$1.list"
  shift
  local stale=0 obj
  [[ -f "$lib" && -f "$list" && "$(printf '%s\n' "$@")" == "$(cat "$list")" ]] || stale=1
  for obj in "$@"; do [[ "$obj" -nt "$lib" ]] && stale=1; done
  if ((stale)); then
    rm -f "$lib"
    ar qc "$lib" "$@"
    printf '%s\n' "$@" > "$list"
  fi
}
archive libfuzz_core.a "${core_objs[@]}"
archive libfuzz_upper.a "${upper_objs[@]}"
# Each target: its own source (with libFuzzer's main) and the shared objects.
pids=()
for target in "${targets[@]}"; do
  bin="$out/$target"
  if [[ -x "$bin" && ! "$root/tests/fuzz/$target.cpp" -nt "$bin" && ! "$out/libfuzz_core.a" -nt "$bin" &&
        ! "$out/libfuzz_upper.a" -nt "$bin" && ! "${BASH_SOURCE[0]}" -nt "$bin" ]]; then
    continue
  fi
  # shellcheck disable=SC2086
  ( $FUZZ_CXX $FUZZ_FLAGS -DKINEVO_FUZZ_DATA_DIR="\"$root/tests/fuzz/data\"" \
      -fsanitize=fuzzer,address,undefined "$root/tests/fuzz/$target.cpp" \
      "$out/libfuzz_upper.a" "$out/libfuzz_core.a" $libs -o "$out/$target.tmp" \
      && mv "$out/$target.tmp" "$out/$target" ) &
  pids+=($!)
  if ((${#pids[@]} >= jobs)); then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
for pid in "${pids[@]}"; do wait "$pid"; done
echo "built: ${targets[*]/#/$out/}"
