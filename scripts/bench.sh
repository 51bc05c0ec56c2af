#!/usr/bin/env bash
# Runs every benchmark program in build/release/bench and prints the results.
set -euo pipefail
cd "$(dirname "$0")/.."
for b in build/release/bench/*_bench; do
  [ -x "$b" ] || continue
  echo "== $b"
  "$b" --benchmark_min_time=0.2 "$@"
done
