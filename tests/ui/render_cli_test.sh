#!/usr/bin/env bash
# kinevo-cli render end to end, headless (no DISPLAY, no Xvfb): three frames
# of the demo's jump as PNG and one as EXR, then errors that name what is
# wrong. usage: render_cli_test.sh KINEVO_CLI PROJECT OUT_DIR
set -euo pipefail
cli=$1 project=$2 out=$3
unset DISPLAY WAYLAND_DISPLAY
rm -rf "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$cli" render "$project" --clip jump --frames 10-12 -o "$out/png/frame_####.png" --size 640x360 \
  > "$out.log" || fail "render exited $?: $(cat "$out.log")"
for f in 0010 0011 0012; do
  [ -s "$out/png/frame_$f.png" ] || fail "frame_$f.png was not written"
done
[ "$(ls "$out/png" | wc -l)" -eq 3 ] || fail "expected 3 files in $out/png, got $(ls "$out/png")"
grep -q "rendered 3 frames of 'jump' at 640x360" "$out.log" || fail "unexpected output: $(cat "$out.log")"

"$cli" render "$project" --clip jump --frames 23 -o "$out/apex.exr" --camera camera > /dev/null \
  || fail "EXR render failed"
[ -s "$out/apex.exr" ] || fail "apex.exr was not written"
head -c 4 "$out/apex.exr" | od -An -tx1 | grep -q "76 2f 31 01" || fail "apex.exr is not OpenEXR"

expect_error() {  # expect_error PATTERN ARGS...
  local pattern=$1
  shift
  if "$cli" render "$@" > /dev/null 2> "$out.err"; then fail "render $* succeeded"; fi
  grep -q -- "$pattern" "$out.err" || fail "render $*: expected '$pattern' in: $(cat "$out.err")"
}
expect_error "no clip 'moonwalk'" "$project" --clip moonwalk --frames 0-2 -o "$out/x_##.png"
expect_error "--frames 30-90: clip 'jump' has frames 0-39" "$project" --clip jump --frames 30-90 -o "$out/x_##.png"
expect_error "--frames 'a-b'" "$project" --clip jump --frames a-b -o "$out/x_##.png"
expect_error ".png or .exr" "$project" --clip jump --frames 0-2 -o "$out/x_##.tif"
expect_error "no camera 'crane'" "$project" --clip jump --frames 0 -o "$out/x.png" --camera crane
touch "$out/file"
expect_error "output directory '$out/file'" "$project" --clip jump --frames 0-1 -o "$out/file/x_##.png"
rm -rf "$out" "$out.log" "$out.err"
echo "render_cli: ok"
