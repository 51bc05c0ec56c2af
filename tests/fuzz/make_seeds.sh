#!/usr/bin/env bash
# Seed inputs made from tests/data for the fuzz targets whose formats have
# test files there (glTF, GLB, BVH, project files), into SEEDS/<target>/.
# The committed corpus (tests/fuzz/corpus/<target>/) already covers them;
# the seeds are passed too so that a new test file reaches the fuzzers
# before the next campaign merges it. Files are named by content hash (no
# clashes between folders); large files are left out or cut down so that
# each execution stays fast.
#
#   tests/fuzz/make_seeds.sh SEEDS
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seeds="$1"
rm -rf "$seeds"
mkdir -p "$seeds"/{gltf_fuzz,glb_fuzz,bvh_fuzz,project_fuzz}
add_seed() {  # add_seed TARGET FILE
  cp "$2" "$seeds/$1/$(sha1sum < "$2" | cut -c1-16)"
}
while IFS= read -r -d '' f; do add_seed gltf_fuzz "$f"; done \
  < <(find "$root/tests/data/gltf" "$root/tests/data/invalid" -name '*.gltf' -size -64k -print0)
# GLB: files up to 16 KiB only (see docs/FUZZING.md, "GLB speed"): the larger
# captures' binary chunks are copied and sampled on every execution without
# reaching any code the small ones do not.
while IFS= read -r -d '' f; do add_seed glb_fuzz "$f"; done \
  < <(find "$root/tests/data/gltf" "$root/tests/data/invalid" -name '*.glb' -size -16k -print0)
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
