#!/usr/bin/env bash
# Table 1 on the locomotion tasks: self-demo (SEEDS_SELF, default 10), then shared-parts (M-A2A),
# CCA, xDIO, IF and CycleGAN (SEEDS, default 10). One process per task,
# side by side (each shares its agent domain's inverse models between methods); each writes its
# own folder under runs/, and the parts are then merged into the leaderboard entries.
# The baselines run in rounds, one seed more for every method per round, so that a sweep cut off
# anywhere leaves the methods of a task with equal seeds (± the round in progress).
# Resumable: rerun to continue; finished runs are skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p runs
SEEDS=${SEEDS:-10}
SEEDS_SELF=${SEEDS_SELF:-10}
B=leaderboard/results
for T in M-A2A M-A2C; do
    # A fresh checkout has no runs/: start each part from its leaderboard entry, whose finished
    # runs the sweep then skips (the merge afterwards puts the same runs back).
    mkdir -p "runs/loco-$T"
    for pair in self-demo:self-demo-locomotion shared-parts:shared-parts cca:cca xdio:xdio if:if cyclegan:cyclegan; do
        part="runs/loco-$T/${pair%%:*}.json" entry="$B/${pair#*:}.json"
        [ -f "$part" ] || [ ! -f "$entry" ] || cp "$entry" "$part"
    done
    ( xdio-bench sweep --method self-demo --task "$T" --seeds "$SEEDS_SELF" --out-dir "runs/loco-$T"
      for N in $(seq 1 "$SEEDS"); do
          if [ "$T" = M-A2A ]; then  # the names match only between the two ants
              xdio-bench sweep --method shared-parts --task "$T" --seeds "$N" --out-dir "runs/loco-$T"
          fi
          xdio-bench sweep --method cca --method xdio --method if --method cyclegan --task "$T" \
              --seeds "$N" --out-dir "runs/loco-$T"
      done
    ) > "runs/loco-$T.log" 2>&1 &
done
wait
bash scripts/merge_locomotion.sh
