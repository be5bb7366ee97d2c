#!/usr/bin/env bash
# Rerun every locomotion entry of one task (default M-A2A: self-demo, shared-parts, CCA, xDIO, IF,
# CycleGAN) on SEEDS seeds (default 10), e.g. after one of its expert's datasets was rebuilt. Two
# processes side by side (even and odd seeds); each runs all the entries of a seed in one call, so
# that they share the seed's inverse dynamics model. Each writes its own folder under runs/; the
# parts are then merged into the leaderboard entries (scripts/merge_locomotion.sh).
# Resumable: rerun to continue; finished runs are skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
T=${1:-M-A2A}
SEEDS=${SEEDS:-10}
methods=(--method self-demo --method cca --method xdio --method if --method cyclegan)
if [ "$T" = M-A2A ]; then methods+=(--method shared-parts); fi  # the names match only between the ants
mkdir -p runs
for half in 0 1; do
    ( for s in $(seq "$half" 2 $((SEEDS - 1))); do
          xdio-bench sweep "${methods[@]}" --task "$T" --seed-start "$s" --seeds 1 --out-dir "runs/loco-$T-$half"
      done
    ) > "runs/loco-$T-$half.log" 2>&1 &
done
wait
bash scripts/merge_locomotion.sh
