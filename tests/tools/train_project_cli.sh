#!/usr/bin/env bash
# `kinevo-cli train PROJECT.kinevo --character C`: trains on the project's
# labelled clips exactly as the editor's Learn panel does. The model it
# writes must be byte-identical to the session API's from the same project
# and seed (train_project_session), and the same text must be what
# --save-in-project keeps as the project's "classifier" extension; an
# incremental retraining likewise; errors name the clip and the character.
# usage: train_project_cli.sh KINEVO_CLI TRAIN_PROJECT_SESSION SOURCE_DIR OUT_DIR
set -u
cli=$1 session=$2 src=$3 out=$4
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }

# The demo with three of the walker's clips labelled (as the inspector would).
sed -e 's/"name": "walker_walk",/"name": "walker_walk", "label": "walk",/' \
    -e 's/"name": "walker_run",/"name": "walker_run", "label": "run",/' \
    -e 's/"name": "walker_kick",/"name": "walker_kick", "label": "kick",/' \
    "$src/assets/demo/demo.kinevo" > "$out/labelled.kinevo"
[ "$(grep -c '"label": ' "$out/labelled.kinevo")" -eq 3 ] || fail "the labels were not inserted"

log=$("$cli" train "$out/labelled.kinevo" --character walker -o "$out/cli_model.json" \
      --save-in-project "$out/trained.kinevo" --quiet) || fail "train exited $?: $log"
echo "$log"
echo "$log" | grep -q '^training on [0-9]* motions (3 labelled clips of walker' ||
  fail "no training summary"
echo "$log" | grep -qE '^training accuracy [0-9]+/[0-9]+ = ' || fail "no training accuracy"
"$session" "$out/labelled.kinevo" walker "$out/session_model.json" || fail "the session API failed"
cmp "$out/cli_model.json" "$out/session_model.json" ||
  fail "kinevo-cli train and the session API made different models"
# The project keeps the very same text as its "classifier" extension.
grep -qF "\"classifier\": $(cat "$out/cli_model.json")" "$out/trained.kinevo" ||
  grep -qF "\"classifier\":$(cat "$out/cli_model.json")" "$out/trained.kinevo" ||
  fail "trained.kinevo does not hold the model as its classifier extension"

# Retrain incrementally from the saved model: CLI and session API agree.
log=$("$cli" train "$out/trained.kinevo" --character walker --incremental \
      -o "$out/cli_retrained.json" --quiet) || fail "incremental train exited $?: $log"
echo "$log" | grep -q '^retraining on ' || fail "no retraining summary"
"$session" "$out/trained.kinevo" walker "$out/session_retrained.json" --incremental ||
  fail "the session API failed to retrain"
cmp "$out/cli_retrained.json" "$out/session_retrained.json" ||
  fail "incremental: kinevo-cli train and the session API made different models"
cmp -s "$out/cli_retrained.json" "$out/cli_model.json" && fail "retraining changed nothing"

# A named clip without a label, and a project without a model to retrain.
log=$("$cli" train "$out/labelled.kinevo" --character walker --clip walker_punch -o "$out/x.json" 2>&1) &&
  fail "an unlabelled --clip was accepted"
echo "$log" | grep -qF "clip 'walker_punch' of character 'walker' has no label" ||
  fail "unexpected error: $log"
log=$("$cli" train "$out/labelled.kinevo" --character walker --incremental -o "$out/x.json" 2>&1) &&
  fail "retraining without a model was accepted"
echo "$log" | grep -qF "has no classifier to retrain yet" || fail "unexpected error: $log"
echo "OK"
