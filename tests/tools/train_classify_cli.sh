#!/usr/bin/env bash
# End-to-end check of `kinevo-cli train` and `kinevo-cli classify`: a small
# model trained on the bundled dataset must print one progress row per epoch
# and the held-out confusion matrix, and then recognise a held-out window of a
# real capture (the last gait cycle of CMU 02_01) as a walk, a held-out
# jump as a jump and a held-out keyed variant (the hook) as a punch; a damaged
# dataset must fail naming the file and JSON path.
# usage: train_classify_cli.sh KINEVO_CLI SOURCE_DIR OUT_DIR
set -u
cli=$1 src=$2 out=$3
mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
dataset=$src/tests/data/learn/standard_motions.json
cmu=$src/tests/data/bvh/cmu

log=$("$cli" train "$dataset" -o "$out/model.json" --hidden 6 --seed 1) ||
  fail "train exited $?: $log"
echo "$log"
# Rows "network attempt epoch train_mse validation_mse mu".
rows=$(echo "$log" | grep -cE '^left_leg +1 +[0-9]+ +[-0-9.e+]+ +[-0-9.e+a-z]+ +[-0-9.e+]+$')
[ "$rows" -ge 2 ] || fail "expected per-epoch rows for left_leg, got $rows"
echo "$log" | grep -q '^held-out confusion matrix (18 motions):$' || fail "no confusion matrix"
echo "$log" | grep -q '^held-out accuracy ' || fail "no held-out accuracy"
[ -s "$out/model.json" ] || fail "no model written"

log=$("$cli" classify "$out/model.json" "$cmu/cmu_02_01_walk.bvh" --start 1.65 --end 2.75) ||
  fail "classify exited $?: $log"
echo "$log"
echo "$log" | grep -qE '^.*cmu_02_01_walk.bvh \[1.650 s to 2.750 s\]: walk  \(walk 0\.[0-9]+' ||
  fail "the held-out walk cycle was not recognised as a walk"
[ "$(echo "$log" | grep -cE '^  (left_leg|right_leg|left_arm|right_arm|spine_head) ')" -eq 5 ] ||
  fail "expected five section rows"

log=$("$cli" classify "$out/model.json" "$cmu/cgspeed_01_01_forward_jumps.bvh" --start 17.8 --end 19.2) ||
  fail "classify exited $?: $log"
echo "$log"
echo "$log" | grep -qE '\]: jump  \(' || fail "the held-out jump was not recognised as a jump"

# A held-out variant of the humanoid's punch, by project and clip name.
log=$("$cli" classify "$out/model.json" "$src/tests/data/learn/humanoid_variants.kinevo:punch_hook") ||
  fail "classify of a variant clip exited $?: $log"
echo "$log" | grep -qE 'humanoid_variants.kinevo:punch_hook: punch  \(' ||
  fail "the held-out hook was not a punch: $log"

# A project clip by name: the humanoid's keyed kick (a training motion).
log=$("$cli" classify "$out/model.json" "$src/assets/demo/demo.kinevo:kick") ||
  fail "classify of a project clip exited $?: $log"
echo "$log" | grep -qE 'demo.kinevo:kick: kick  \(' || fail "the demo kick was not a kick: $log"

# A damaged dataset: the error names the file and the JSON path.
sed 's/"start": 0.3,/"start": "soon",/' "$dataset" > "$out/bad.json"
sed -i "s|\.\./\.\./\.\./assets|$src/assets|g; s|\.\./bvh|$src/tests/data/bvh|g" "$out/bad.json"
sed -i "s|\"humanoid_variants.kinevo\"|\"$src/tests/data/learn/humanoid_variants.kinevo\"|" "$out/bad.json"
if err=$("$cli" train "$out/bad.json" -o "$out/bad_model.json" 2>&1); then
  fail "a bad dataset was accepted"
fi
echo "$err" | grep -q 'bad.json /examples/[0-9]*/start: expected a number, got a string' ||
  fail "unexpected error text: $err"
[ ! -e "$out/bad_model.json" ] || fail "a bad dataset still wrote a model"
echo "train / classify CLI: ok"
