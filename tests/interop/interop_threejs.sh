#!/usr/bin/env bash
# Interop stage, three.js: exports every demo clip in one .glb and, in ONE
# Node.js run, loads it with GLTFLoader and plays each clip with an
# AnimationMixer; every joint at every frame must match Kinevo's FK (1 mm),
# each character a root node named after it at its scene placement (0.1 mm),
# one animation per clip named after it.
# Usage: interop_threejs.sh KINEVO_CLI INTEROP_FK SOURCE_DIR WORK_DIR
set -euo pipefail
cli=$1 fk=$2 src=$3 work=$4
modules="$src/tests/tools/node_modules"
if ! command -v node > /dev/null || [ ! -f "$modules/three/package.json" ]; then
  echo "interop.threejs: node or the npm package three is missing; run scripts/install-deps.sh"
  exit 1
fi
rm -rf "$work" && mkdir -p "$work"
demo="$src/assets/demo/demo.kinevo"
"$cli" export "$demo" --all -o "$work/demo.glb" > /dev/null
"$fk" "$demo" "$work/fk.json"
node "$src/tests/interop/threejs_check.mjs" "$modules" "$work/demo.glb" "$work/fk.json" 1.0
echo "interop.threejs: ok"
