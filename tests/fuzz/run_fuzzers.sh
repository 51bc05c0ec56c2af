#!/usr/bin/env bash
# The fuzzing stage of `make test` (scripts/test.sh): builds the libFuzzer
# targets for glTF, GLB, BVH and project files (clang, ASan + UBSan, see
# build_fuzzers.sh) into build/fuzz, then runs each for a fixed time on a seed
# corpus made from tests/data. Fails when any target finds a crash, a
# sanitizer report, a leak, an input that runs longer than 10 s or memory
# beyond 2 GB.
#
#   tests/fuzz/run_fuzzers.sh                 every target, FUZZ_SECONDS each
#   tests/fuzz/run_fuzzers.sh bvh_fuzz ...    only these targets
#
# Environment: FUZZ_SECONDS (default 20) per target; FUZZ_OUT (default
# build/fuzz); JOBS (default nproc) compiles and targets run at once;
# FUZZ_SEED (default 1) libFuzzer's random seed.
#
# A failing target leaves its input in build/fuzz/runs/<target>/crash-<sha1>
# (or timeout-, oom-, leak-); reproduce with `build/fuzz/<target> FILE`, fix,
# and add a regression test in tests/core/ named after the problem.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${FUZZ_OUT:-$root/build/fuzz}"
seconds="${FUZZ_SECONDS:-20}"
jobs="${JOBS:-$(nproc)}"
seed="${FUZZ_SEED:-1}"
if (($#)); then targets=("$@"); else targets=(gltf_fuzz glb_fuzz bvh_fuzz project_fuzz); fi

command -v "${CXX:-clang++}" > /dev/null || {
  echo "run_fuzzers.sh: ${CXX:-clang++} not found (scripts/install-deps.sh installs clang and libclang-rt-14-dev)"
  exit 1
}
JOBS="$jobs" "$root/tests/fuzz/build_fuzzers.sh" "$out"

# --- Seed corpora, rebuilt every run from tests/data. Files are named by
# content hash (no clashes between folders); large files are left out or cut
# down so that each execution stays fast.
seeds="$out/seeds"
rm -rf "$seeds"
mkdir -p "$seeds"/{gltf_fuzz,glb_fuzz,bvh_fuzz,project_fuzz}
add_seed() {  # add_seed TARGET FILE
  cp "$2" "$seeds/$1/$(sha1sum < "$2" | cut -c1-16)"
}
while IFS= read -r -d '' f; do add_seed gltf_fuzz "$f"; done \
  < <(find "$root/tests/data/gltf" "$root/tests/data/invalid" -name '*.gltf' -size -64k -print0)
while IFS= read -r -d '' f; do add_seed glb_fuzz "$f"; done \
  < <(find "$root/tests/data/gltf" "$root/tests/data/invalid" -name '*.glb' -size -128k -print0)
while IFS= read -r -d '' f; do add_seed project_fuzz "$f"; done \
  < <(find "$root/tests/data/project" -name '*.kinevo' -size -64k -print0)
# BVH captures are megabytes: keep the hierarchy and the first three frames,
# once with LF and once with CRLF line ends.
while IFS= read -r -d '' f; do
  short="$seeds/bvh_fuzz/short.bvh"
  awk '
    { sub(/\r$/, "") }
    /^[ \t]*Frames:/ { print "Frames: 3"; motion = 1; next }
    motion && /^[ \t]*Frame Time:/ { print; frames = 0; data = 1; next }
    data { print; if (++frames == 3) exit; next }
    { print }' "$f" > "$short"
  add_seed bvh_fuzz "$short"
  sed 's/$/\r/' "$short" > "$short.crlf"
  add_seed bvh_fuzz "$short.crlf"
  rm -f "$short" "$short.crlf"
done < <(find "$root/tests/data/bvh" -name '*.bvh' -print0)

# --- Runs: JOBS targets at a time, each with a fresh working corpus.
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
run_one() {  # run_one TARGET: the fuzzer's exit status goes to runs/TARGET/status
  local target=$1 dir="$out/runs/$1" rc=0
  "$out/$target" -max_total_time="$seconds" -seed="$seed" -timeout=10 -rss_limit_mb=2048 -max_len=131072 \
    -print_final_stats=1 -artifact_prefix="$dir/" "$dir/corpus" "$seeds/$target" > "$dir/log" 2>&1 || rc=$?
  echo "$rc" > "$dir/status"
}
for target in "${targets[@]}"; do
  [[ -x "$out/$target" ]] || { echo "run_fuzzers.sh: no target $out/$target"; exit 1; }
  rm -rf "$out/runs/$target"
  mkdir -p "$out/runs/$target/corpus"
  run_one "$target" &
  while (($(jobs -rp | wc -l) >= jobs)); do sleep 0.2; done
done
wait
status=0
for target in "${targets[@]}"; do
  dir="$out/runs/$target"
  if [[ "$(cat "$dir/status")" == 0 ]]; then
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log")
    cov=$(grep -o 'cov: [0-9]*' "$dir/log" | tail -1)
    echo "fuzz $target: ${seconds}s, ${execs:-?} inputs, ${cov:-cov: ?}, no crash"
  else
    status=1
    echo "fuzz $target: FAILED (log: $dir/log)"
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$dir/log" | head -20 || true
    ls "$dir"/crash-* "$dir"/timeout-* "$dir"/oom-* "$dir"/leak-* 2> /dev/null || true
  fi
done
exit $status
