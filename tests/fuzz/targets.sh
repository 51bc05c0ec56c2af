# Sourced by run_fuzzers.sh and scripts/fuzz.sh: the fuzz targets and the
# longest input each is given (libFuzzer's -max_len). build_fuzzers.sh builds
# the same list. The lengths are a little above the largest useful corpus
# file of each format: longer inputs only cost time (docs/FUZZING.md).
# shellcheck disable=SC2034  # used by the scripts that source this file
fuzz_targets=(gltf_fuzz glb_fuzz bvh_fuzz project_fuzz joint_map_fuzz classifier_fuzz dataset_fuzz
  mogen_memory_fuzz evolution_fuzz evolve_config_fuzz preferences_fuzz assimp_fuzz)
declare -A fuzz_max_len=(
  [gltf_fuzz]=65536 [glb_fuzz]=16384 [bvh_fuzz]=16384 [project_fuzz]=65536 [joint_map_fuzz]=4096
  [classifier_fuzz]=16384 [dataset_fuzz]=8192 [mogen_memory_fuzz]=16384 [evolution_fuzz]=16384
  [evolve_config_fuzz]=4096 [preferences_fuzz]=4096 [assimp_fuzz]=131072)
# The short runs of `make test` (run_fuzzers.sh without arguments) leave out
# assimp_fuzz: within 8 s it reaches an ai_assert inside Debian's Assimp
# 5.2.5 (FBXConverter.cpp:1523, `out_idx != nullptr`) that aborts the
# process, which Kinevo cannot catch in-process (docs/FUZZING.md). `make
# fuzz` still runs it, and it is run by name: run_fuzzers.sh assimp_fuzz.
# shellcheck disable=SC2034
fuzz_quick_targets=(gltf_fuzz glb_fuzz bvh_fuzz project_fuzz joint_map_fuzz classifier_fuzz
  dataset_fuzz mogen_memory_fuzz evolution_fuzz evolve_config_fuzz preferences_fuzz)
# Extra libFuzzer flags per target. Assimp leaks inside libassimp / libz on
# some malformed files (docs/FUZZING.md), so its target runs without leak
# detection; every other target keeps it.
declare -A fuzz_flags=([assimp_fuzz]="-detect_leaks=0")
