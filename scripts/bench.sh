#!/usr/bin/env bash
# Runs every benchmark program in build/release/bench and prints the results.
set -euo pipefail
cd "$(dirname "$0")/.."
for b in build/release/bench/*_bench; do
  [ -x "$b" ] || continue
  echo "== $b"
  if [ "$(basename "$b")" = editor_frame_bench ]; then
    # Opens real windows (the editor and ImGui's example): under Xvfb.
    xvfb-run -a -s "-screen 0 1280x720x24" "$b" "$@"
    continue
  fi
  "$b" --benchmark_min_time=0.2 "$@"
done
