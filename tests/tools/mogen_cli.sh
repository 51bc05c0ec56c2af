#!/usr/bin/env bash
# End-to-end check of `kinevo-cli mogen`:
#   train     on the CMU walk capture (retargeted onto the humanoid) writes a
#             memory file that names its channels; a missing capture fails
#             naming the file;
#   complete  drives the demo's walk by its hips with that memory and writes
#             a project that `kinevo-cli info` loads, holding "walk mogen"; a
#             damaged memory fails naming the file and the JSON path; an
#             unknown --control joint is named;
#   eval      on the walk capture prints the table with every completer.
# usage: mogen_cli.sh KINEVO_CLI SOURCE_DIR OUT_DIR
set -u
cli=$1 src=$2 out=$3
mkdir -p "$out"
rm -f "$out/bad.kinevo" "$out/completed.kinevo" "$out/walk_memory.json"
fail() { echo "FAIL: $*"; exit 1; }
walk=$src/tests/data/bvh/cmu/cmu_02_01_walk.bvh
demo=$src/assets/demo/demo.kinevo

log=$("$cli" mogen train "$walk" -o "$out/walk_memory.json") || fail "train exited $?: $log"
echo "$log"
echo "$log" | grep -q 'learned 86 steps' || fail "expected 86 learned steps: $log"
grep -q '"format":"kinevo-mogen-memory"' "$out/walk_memory.json" || fail "no memory file"
grep -q '"name":"hips.tx/step"' "$out/walk_memory.json" || fail "the root's x is not a velocity channel"

if err=$("$cli" mogen train "$out/missing.bvh" -o "$out/x.json" 2>&1); then fail "a missing capture was accepted"; fi
echo "$err" | grep -q 'missing.bvh' || fail "the error does not name the capture: $err"

log=$("$cli" mogen complete "$out/walk_memory.json" --control hips --input "$demo:walk" \
  -o "$out/completed.kinevo") || fail "complete exited $?: $log"
echo "$log"
echo "$log" | grep -q 'clip "walk mogen": 34 steps, 6 DOFs driven, 44 completed by copy' ||
  fail "unexpected complete output: $log"
info=$("$cli" info "$out/completed.kinevo") || fail "info could not load the output: $info"
echo "$info" | grep -q '^  walk mogen (humanoid): 1.100 s at 30 fps, 34 frames, 50 channels' ||
  fail "no completed clip: $info"

sed 's/"maxlen":[0-9]*/"maxlen":"eight"/' "$out/walk_memory.json" > "$out/bad_memory.json"
if err=$("$cli" mogen complete "$out/bad_memory.json" --control hips --input "$demo:walk" \
  -o "$out/bad.kinevo" 2>&1); then fail "a damaged memory was accepted"; fi
echo "$err" | grep -q 'bad_memory.json /settings/maxlen: expected an integer, got a string' ||
  fail "unexpected error text: $err"
[ ! -e "$out/bad.kinevo" ] || fail "a damaged memory still wrote a project"

if err=$("$cli" mogen complete "$out/walk_memory.json" --control hips,tail --input "$demo:walk" \
  -o "$out/bad.kinevo" 2>&1); then fail "an unknown joint was accepted"; fi
echo "$err" | grep -q '"tail" is neither a joint nor a DOF' || fail "unexpected error text: $err"

log=$("$cli" mogen eval "$walk" --ahead 5 2>"$out/eval_progress.txt") || fail "eval exited $?: $log"
echo "$log"
for c in mogen-paper-copy mogen-paper-velocity mogen-copy mogen-velocity mogen-blend hold linear nearest; do
  echo "$log" | grep -q "^| hips | $c | " || fail "no row for $c: $log"
done
grep -q 'mogen eval: 16 / 16 runs' "$out/eval_progress.txt" || fail "no progress lines"
# The target's ratios: hold against itself is 1.00, and every row has both.
echo "$log" | grep -q '| angle ÷ hold | angle ÷ nearest |$' || fail "no ratio columns: $log"
echo "$log" | grep -q '^| hips | hold | .* | 1.00 | [0-9.]* |$' || fail "hold ÷ hold is not 1.00: $log"
echo "PASS"
