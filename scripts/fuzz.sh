#!/usr/bin/env bash
# A fuzzing campaign (`make fuzz SECONDS=N`): runs every libFuzzer target
# (tests/fuzz/, built by build_fuzzers.sh with ASan + UBSan) for SECONDS each,
# one target at a time under `nice` (the machine is shared), starting from the
# committed corpus; then merges what it found into tests/fuzz/corpus/<target>/
# with libFuzzer's -merge=1 (only inputs that add coverage are kept, so the
# corpus stays small) and copies every crashing input to
# tests/fuzz/regressions/<target>/, where `ctest -L fuzz` replays it. Prints,
# per target: inputs run, exec/s, coverage (cov / ft), corpus files and size,
# findings. Commit the corpus afterwards; fix each finding (docs/FUZZING.md).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]   SECONDS per target (default 60)
#
# Environment: FUZZ_OUT (default build/fuzz), FUZZ_SEED (default: from the
# clock; printed, so a run can be repeated), JOBS (compile jobs), FUZZ_NICE
# (the niceness of the fuzzer, default 10; 0 for a campaign that must reach
# its input count on a machine others are building on).
# Exits 1 when any target found something.
set -euo pipefail
seconds="${1:-60}"
(($#)) && shift
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${FUZZ_OUT:-$root/build/fuzz}"
seed="${FUZZ_SEED:-$(date +%s)}"
niceness="${FUZZ_NICE:-10}"
source "$root/tests/fuzz/targets.sh"
if (($#)); then targets=("$@"); else targets=("${fuzz_targets[@]}"); fi
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -ge 1 ]] || { echo "fuzz.sh: SECONDS must be a whole number >= 1"; exit 2; }

"$root/tests/fuzz/build_fuzzers.sh" "$out"
"$root/tests/fuzz/make_seeds.sh" "$out/seeds"
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
echo "fuzz.sh: ${seconds} s per target, seed $seed"
status=0
summary=()
for target in "${targets[@]}"; do
  [[ -x "$out/$target" ]] || { echo "fuzz.sh: no target $out/$target"; exit 1; }
  corpus="$root/tests/fuzz/corpus/$target"
  dir="$out/campaign/$target"
  rm -rf "$dir"
  mkdir -p "$dir/new" "$dir/merged" "$corpus"
  inputs=("$corpus")
  [[ -d "$out/seeds/$target" ]] && inputs+=("$out/seeds/$target")
  # -fork would survive a crash and go on, but keeps fewer statistics; a
  # finding ends this target's run (its input is kept below), not the campaign.
  rc=0
  extra=()
  read -r -a extra <<< "${fuzz_flags[$target]:-}"
  nice -n "$niceness" "$out/$target" -max_total_time="$seconds" -seed="$seed" -timeout=10 -rss_limit_mb=2048 \
    -max_len="${fuzz_max_len[$target]}" -print_final_stats=1 -artifact_prefix="$dir/" \
    "${extra[@]}" "$dir/new" "${inputs[@]}" > "$dir/log" 2>&1 || rc=$?
  findings=0
  for f in "$dir"/crash-* "$dir"/timeout-* "$dir"/oom-* "$dir"/leak-* "$dir"/slow-unit-*; do
    [[ -e "$f" ]] || continue
    case "$(basename "$f")" in slow-unit-*) continue ;; esac
    mkdir -p "$root/tests/fuzz/regressions/$target"
    cp "$f" "$root/tests/fuzz/regressions/$target/"
    findings=$((findings + 1))
  done
  if ((rc != 0 && findings == 0)); then findings=1; fi  # e.g. a failed check without an artifact
  # Merge: the smallest set of inputs (old corpus, new finds, seeds) with the
  # same coverage, into a fresh folder that then replaces the corpus.
  nice -n "$niceness" "$out/$target" -merge=1 -timeout=10 -rss_limit_mb=2048 -max_len="${fuzz_max_len[$target]}" \
    "${extra[@]}" "$dir/merged" "$corpus" "$dir/new" "${inputs[@]:1}" > "$dir/merge.log" 2>&1 || {
    echo "fuzz.sh: merging $target failed (log: $dir/merge.log); the corpus is unchanged"
    status=1
  }
  if [[ -n "$(ls -A "$dir/merged")" ]]; then
    find "$corpus" -type f -delete
    cp "$dir/merged"/* "$corpus/"
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$dir/log")
  cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$dir/log" | tail -1)
  files=$(find "$corpus" -type f | wc -l)
  bytes=$(du -sb "$corpus" | cut -f1)
  line=$(printf '%-18s %10s inputs %7s exec/s  %-22s corpus %4d files %8d bytes  findings %d' \
    "$target" "${execs:-?}" "${rate:-?}" "${cov:-cov: ?}" "$files" "$bytes" "$findings")
  echo "$line"
  summary+=("$line")
  if ((findings)); then
    status=1
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written' "$dir/log" | head -10 || true
  fi
done
echo "== fuzz.sh summary (${seconds} s per target, seed $seed)"
printf '%s\n' "${summary[@]}"
exit $status
