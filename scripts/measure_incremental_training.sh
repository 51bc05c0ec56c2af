#!/usr/bin/env bash
# Incremental retraining (warm start) against a full retrain on the same
# labelled clips, as docs/LEARNING.md "Training in the editor" reports it.
# Project: the twelve keyed variants of tests/data/learn/humanoid_variants.kinevo.
#   A: one clip of each label (walk_long_stride, run_jog, kick_low,
#      punch_jab_left, jump_hop) labelled, trained from scratch and saved in
#      the project;
#   B: the other seven labelled too, then (i) retrained incrementally from
#      A's model (--incremental, 20 epochs a network) and (ii) trained from
#      scratch on all twelve.
# Held out: the ten keyed clips of assets/demo/demo.kinevo (the humanoid's
# five and the walker's five, retargeted by joint name).
# usage: scripts/measure_incremental_training.sh [SEED] [BUILD_DIR]
set -u
seed=${1:-1}
build=${2:-build/release}
cli=$build/app/kinevo-cli
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
proj=tests/data/learn/humanoid_variants.kinevo
label() {  # label IN OUT CLIP LABEL ...: the project with those clips labelled
  local in=$1 o=$2 args=()
  shift 2
  while [ $# -gt 0 ]; do
    args+=(-e "s/\"name\": \"$1\",/\"name\": \"$1\", \"label\": \"$2\",/")
    shift 2
  done
  sed "${args[@]}" "$in" > "$o"
}
run() {  # run NAME ARGS...: trains, prints accuracy and CPU time
  local name=$1
  shift
  /usr/bin/time -f "$name: %U s user, %e s wall" "$cli" train "$@" --seed "$seed" --quiet |
    grep '^training accuracy' | sed "s/^/$name: /"
}
label $proj "$out/a.kinevo" walk_long_stride walk run_jog run kick_low kick punch_jab_left punch \
  jump_hop jump
run "A full" "$out/a.kinevo" --character humanoid --save-in-project "$out/a_trained.kinevo" \
  -o "$out/a.json"
label "$out/a_trained.kinevo" "$out/b.kinevo" walk_short_quick walk run_sprint run kick_high kick \
  kick_left kick punch_hook punch punch_hook_left punch jump_tuck jump
run "B incremental" "$out/b.kinevo" --character humanoid --incremental -o "$out/b_incremental.json"
run "B full" "$out/b.kinevo" --character humanoid -o "$out/b_full.json"
for model in a b_incremental b_full; do
  n=0 ok=0 line=""
  for clip in walk run kick punch jump walker_walk walker_run walker_kick walker_punch walker_jump; do
    got=$("$cli" classify "$out/$model.json" assets/demo/demo.kinevo:$clip | head -1 |
          sed 's/.*: \([a-z]*\)  (.*/\1/')
    n=$((n + 1))
    [ "$got" = "${clip#walker_}" ] && ok=$((ok + 1))
    line+="$clip=$got "
  done
  echo "$model held out: $ok/$n  ($line)"
done
