#!/usr/bin/env bash
# End-to-end check of `kinevo-cli evolve`: a tiny run on the demo project must
# exit 0, print one progress row per generation, and write a project that
# `kinevo-cli info` loads and that holds the evolved clips; a config with a
# bad value must fail naming the file and the JSON path; evolving into a
# project that holds evolved clips keeps them; --session then --resume
# continues as one longer run.
# With MAKE_CLASSIFIER (tests/tools/make_classifier.cpp) it also trains a
# small classifier and evolves with a "must be a kick" constraint, and checks
# that a model of another character is refused.
# usage: evolve_cli.sh KINEVO_CLI DEMO_PROJECT CONFIG OUT_DIR [MAKE_CLASSIFIER]
set -u
cli=$1 demo=$2 config=$3 out=$4 make_classifier=${5:-}
mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }

log=$("$cli" evolve "$demo" --config "$config" -o "$out/best.kinevo") || fail "evolve exited $?: $log"
echo "$log"
# Generations 0..3, each a row "generation best mean".
rows=$(echo "$log" | grep -cE '^ +[0-3] +[-0-9.e+]+ +[-0-9.e+]+$')
[ "$rows" -eq 4 ] || fail "expected 4 progress rows, got $rows"

info=$("$cli" info "$out/best.kinevo") || fail "info could not load the output: $info"
echo "$info" | grep -q '^  evolved_1 (walker): 1.200 s' || fail "no evolved_1 clip: $info"
echo "$info" | grep -q '^  evolved_2 (walker)' || fail "no evolved_2 clip: $info"
echo "$info" | grep -q '^clips: 12$' || fail "expected 12 clips: $info"

# A bad config: the error names the file and the JSON path.
sed 's/"tournament_size": 2/"tournament_size": "two"/' "$config" > "$out/bad.json"
if err=$("$cli" evolve "$demo" --config "$out/bad.json" -o "$out/bad.kinevo" 2>&1); then
  fail "a bad config was accepted"
fi
echo "$err" | grep -q 'bad.json /selection/tournament_size: expected an integer' ||
  fail "unexpected error text: $err"
[ ! -e "$out/bad.kinevo" ] || fail "a bad config still wrote a project"

# Evolving again into the output keeps its evolved clips: the new ones get
# unique names (the session's keep is an added clip, never a replacement).
log=$("$cli" evolve "$out/best.kinevo" --config "$config" -o "$out/again.kinevo") ||
  fail "evolve into its own output exited $?: $log"
info=$("$cli" info "$out/again.kinevo") || fail "info could not load the output: $info"
echo "$info" | grep -q '^  evolved_1 (2) (walker): 1.200 s' || fail "no evolved_1 (2) clip: $info"
echo "$info" | grep -q '^clips: 14$' || fail "expected 14 clips: $info"

# --session saves the run's history in the output; --resume continues it
# exactly as one longer run: generations 4 and 5 of a 3 + 2 run print the
# same rows as those of a 5-generation run.
log=$("$cli" evolve "$demo" --config "$config" --session -o "$out/session.kinevo") ||
  fail "evolve --session exited $?: $log"
grep -q '"evolution"' "$out/session.kinevo" || fail "--session wrote no evolution document"
resumed=$("$cli" evolve "$out/session.kinevo" --resume --generations 2 -o "$out/resumed.kinevo") ||
  fail "evolve --resume exited $?: $resumed"
long=$("$cli" evolve "$demo" --config "$config" --generations 5 -o "$out/long.kinevo") ||
  fail "evolve --generations 5 exited $?: $long"
tail_resumed=$(echo "$resumed" | grep -E '^ +[45] ')
tail_long=$(echo "$long" | grep -E '^ +[45] ')
[ -n "$tail_long" ] && [ "$tail_resumed" = "$tail_long" ] ||
  fail "a resumed run differs from one longer run: '$tail_resumed' vs '$tail_long'"
if err=$("$cli" evolve "$demo" --resume -o "$out/none.kinevo" 2>&1); then
  fail "--resume of a project without a session was accepted"
fi
echo "$err" | grep -q 'no evolution session saved in the project' || fail "unexpected error: $err"

if [ -n "$make_classifier" ]; then
  "$make_classifier" "$demo" "$out/walker_model.json" || fail "could not train the classifier"
  # The model path is relative to the config file.
  term='{"term": "classifier", "weight": 0.5, "model": "walker_model.json", "label": "kick", "mode": "must_be"},'
  sed "s|\"fitness\": \[|\"fitness\": [ $term|" "$config" > "$out/classifier.json"
  log=$("$cli" evolve "$demo" --config "$out/classifier.json" -o "$out/classified.kinevo" 2>&1) ||
    fail "evolve with a classifier exited $?: $log"
  "$cli" info "$out/classified.kinevo" | grep -q '^  evolved_1 (walker)' || fail "no evolved_1 clip"
  sed 's|"label": "kick"|"label": "kik"|' "$out/classifier.json" > "$out/bad_label.json"
  if err=$("$cli" evolve "$demo" --config "$out/bad_label.json" -o "$out/bad.kinevo" 2>&1); then
    fail "an unknown class was accepted"
  fi
  echo "$err" | grep -q 'bad_label.json /fitness/0: .*walker_model.json has no class "kik"' ||
    fail "unexpected error text: $err"
  # A model that says it reads another character is refused, naming both.
  # (A later duplicate key wins; the model file is compact JSON, learn::ClassifierText.)
  sed 's|"format": *"kinevo-motion-classifier",|"format":"kinevo-motion-classifier","character":"humanoid",|' \
    "$out/walker_model.json" > "$out/humanoid_model.json"
  sed 's|walker_model.json|humanoid_model.json|' "$out/classifier.json" > "$out/other_character.json"
  if err=$("$cli" evolve "$demo" --config "$out/other_character.json" -o "$out/bad.kinevo" 2>&1); then
    fail "a model of another character was accepted"
  fi
  echo "$err" | grep -q 'other_character.json /fitness/0: .*humanoid_model.json: the classifier was trained for character "humanoid", but the evolved character is "walker"' ||
    fail "unexpected error text: $err"
fi
echo "ok"
