#!/usr/bin/env bash
# Opens a project (default: the bundled demo). Until the editor lands, the
# headless CLI prints what it loaded.
set -euo pipefail
cd "$(dirname "$0")/.."
project=${1:-assets/demo/demo.kinevo}
if [ -x build/release/app/kinevo ]; then
  if [ -z "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
    echo "run.sh: no display. Run the editor under a virtual one:"
    echo "  xvfb-run -a -s '-screen 0 1280x720x24' build/release/app/kinevo $project"
    exit 1
  fi
  exec build/release/app/kinevo "$project"
fi
exec build/release/app/kinevo-cli info "$project"
