#!/usr/bin/env bash
# Exports every clip of the demo project with kinevo-cli (one .glb per clip,
# and all clips in one .gltf), runs the Khronos glTF validator on each file
# (zero errors and zero warnings required), then imports a CMU capture
# retargeted onto the demo humanoid and checks the resulting project loads.
# Usage: export_validate.sh KINEVO_CLI SOURCE_DIR WORK_DIR
set -euo pipefail
cli=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
demo="$src/assets/demo/demo.kinevo"

clips=$("$cli" info "$demo" | sed -n 's/^  \([A-Za-z0-9_]*\) (.*): [0-9.]* s at .*/\1/p')
[ -n "$clips" ] || { echo "no clips listed by kinevo-cli info"; "$cli" info "$demo"; exit 1; }
count=0
while IFS= read -r clip; do
  "$cli" export "$demo" --clip "$clip" -o "$work/$clip.glb" > /dev/null
  count=$((count + 1))
done <<< "$clips"
"$cli" export "$demo" --all -o "$work/all.gltf"
[ -f "$work/all.bin" ] || { echo "all.gltf was written without its all.bin"; exit 1; }
echo "exported $count clips"
bash "$src/tests/tools/validate_gltf.sh" "$work"/*.glb "$work/all.gltf"

# Bad requests fail with a message, never a crash.
if "$cli" export "$demo" --clip no_such_clip -o "$work/x.glb" 2> "$work/err.txt"; then
  echo "exporting a missing clip succeeded"; exit 1
fi
grep -q "no clip named 'no_such_clip'" "$work/err.txt"

# BVH in, retargeted onto the humanoid, saved, loadable.
"$cli" import "$src/tests/data/bvh/cmu/cmu_02_01_walk.bvh" --into "$demo" --retarget humanoid \
  -o "$work/with_capture.kinevo"
"$cli" info "$work/with_capture.kinevo" | grep -q '^  cmu_02_01_walk (humanoid)'
echo "export_validate: ok"
