#!/usr/bin/env bash
# Interop stage, Blender: exports every demo clip in one .glb, imports it in
# ONE background Blender run (Debian's 3.4, default import settings) and
# checks every joint of every clip at every frame against Kinevo's FK (1 mm),
# one armature per character named after it, no bone renamed, NLA tracks
# named after the clips. Then the reverse: blender_make.py builds a file with
# several actions (Bezier, BACK / ELASTIC / SINE easing, constant, linear
# keys, starting at frame 1), Kinevo imports and re-exports it, and Blender's
# own evaluation of its actions is compared with the re-export (0.5 mm).
# Usage: interop_blender.sh KINEVO_CLI INTEROP_FK SOURCE_DIR WORK_DIR
set -euo pipefail
cli=$1 fk=$2 src=$3 work=$4
if ! command -v blender > /dev/null; then
  echo "interop.blender: blender is not installed; run scripts/install-deps.sh (Debian's blender 3.4)"
  exit 1
fi
rm -rf "$work" && mkdir -p "$work"
demo="$src/assets/demo/demo.kinevo"
here="$src/tests/interop"
run_blender() {
  # Blender exits 0 on a Python error unless told otherwise.
  blender -b --factory-startup --python-exit-code 1 --python "$@" 2> "$work/blender_err.txt" |
    grep -E '^(blender|reverse|FAIL)' || { cat "$work/blender_err.txt"; return 1; }
  return "${PIPESTATUS[0]}"
}

"$cli" export "$demo" --all -o "$work/demo.glb" > /dev/null
"$fk" "$demo" "$work/fk.json"
run_blender "$here/blender_check.py" -- "$work/demo.glb" "$work/fk.json" 1.0

# The reverse: a Blender-made file through Kinevo and back.
run_blender "$here/blender_make.py" -- "$work/blender_made.glb" "$work/blender_made.json"
"$cli" import "$work/blender_made.glb" -o "$work/blender_made.kinevo" > /dev/null
"$cli" export "$work/blender_made.kinevo" --all -o "$work/reexport.glb" > /dev/null
run_blender "$here/blender_reverse.py" -- "$work/reexport.glb" "$work/blender_made.json" 0.5
echo "interop.blender: ok"
