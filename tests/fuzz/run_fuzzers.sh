#!/usr/bin/env bash
# The fuzzing stage of `make test` (scripts/test.sh): builds the libFuzzer
# targets (clang, ASan + UBSan, see build_fuzzers.sh) into build/fuzz, then
# runs each for a fixed time, starting from its committed corpus
# (tests/fuzz/corpus/<target>/, grown by `make fuzz` campaigns) and the seeds
# made from tests/data (make_seeds.sh). The committed corpus is only read:
# what a run finds goes to build/fuzz/runs/<target>/corpus. Fails when any
# target finds a crash, a sanitizer report, a leak, an input that runs longer
# than 10 s or memory beyond 2 GB.
#
#   tests/fuzz/run_fuzzers.sh                 every target, FUZZ_SECONDS each
#   tests/fuzz/run_fuzzers.sh bvh_fuzz ...    only these targets
#
# Environment: FUZZ_SECONDS (default 8: ten targets, two at a time, take the
# 40 s that four targets of 20 s took before the corpus was committed) per
# target; FUZZ_OUT (default build/fuzz); JOBS (default nproc) compiles and
# targets run at once; FUZZ_SEED (default 1) libFuzzer's random seed.
#
# A failing target leaves its input in build/fuzz/runs/<target>/crash-<sha1>
# (or timeout-, oom-, leak-); reproduce with `build/fuzz/<target> FILE`, fix,
# copy the input to tests/fuzz/regressions/<target>/ (ctest -L fuzz replays
# it) and add a regression test in the reader's module (docs/FUZZING.md).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${FUZZ_OUT:-$root/build/fuzz}"
seconds="${FUZZ_SECONDS:-8}"
jobs="${JOBS:-$(nproc)}"
seed="${FUZZ_SEED:-1}"
source "$root/tests/fuzz/targets.sh"
if (($#)); then targets=("$@"); else targets=("${fuzz_quick_targets[@]}"); fi

command -v "${CXX:-clang++}" > /dev/null || {
  echo "run_fuzzers.sh: ${CXX:-clang++} not found (scripts/install-deps.sh installs clang and libclang-rt-14-dev)"
  exit 1
}
JOBS="$jobs" "$root/tests/fuzz/build_fuzzers.sh" "$out"
"$root/tests/fuzz/make_seeds.sh" "$out/seeds"

# --- Runs: JOBS targets at a time, each with a fresh working corpus.
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
run_one() {  # run_one TARGET: the fuzzer's exit status goes to runs/TARGET/status
  local target=$1 dir="$out/runs/$1" rc=0
  local inputs=("$root/tests/fuzz/corpus/$target")
  [[ -d "$out/seeds/$target" ]] && inputs+=("$out/seeds/$target")
  local extra=()
  read -r -a extra <<< "${fuzz_flags[$target]:-}"
  "$out/$target" -max_total_time="$seconds" -seed="$seed" -timeout=10 -rss_limit_mb=2048 \
    -max_len="${fuzz_max_len[$target]}" -print_final_stats=1 -artifact_prefix="$dir/" \
    "${extra[@]}" \
    "$dir/corpus" "${inputs[@]}" > "$dir/log" 2>&1 || rc=$?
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
    cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$dir/log" | tail -1)
    echo "fuzz $target: ${seconds}s, ${execs:-?} inputs, ${cov:-cov: ?}, no crash"
  else
    status=1
    echo "fuzz $target: FAILED (log: $dir/log)"
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$dir/log" | head -20 || true
    ls "$dir"/crash-* "$dir"/timeout-* "$dir"/oom-* "$dir"/leak-* 2> /dev/null || true
  fi
done
exit $status
