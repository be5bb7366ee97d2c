#!/usr/bin/env bash
# Table 1 on the locomotion tasks: self-demo (SEEDS_SELF, default 5), then shared-parts (M-A2A),
# CCA, xDIO, IF and CycleGAN (SEEDS, default 3). One process per task, side by side (each shares
# its agent domain's inverse models between methods); each writes its own folder under runs/,
# and the parts are then merged into the leaderboard entries. Resumable: rerun to continue;
# finished runs are skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p runs
SEEDS=${SEEDS:-3}
SEEDS_SELF=${SEEDS_SELF:-5}
for T in M-A2A M-A2C; do
    ( xdio-bench sweep --method self-demo --task "$T" --seeds "$SEEDS_SELF" --out-dir "runs/loco-$T"
      if [ "$T" = M-A2A ]; then  # the names match only between the two ants
          xdio-bench sweep --method shared-parts --task "$T" --seeds "$SEEDS" --out-dir "runs/loco-$T"
      fi
      xdio-bench sweep --method cca --method xdio --method if --method cyclegan --task "$T" \
          --seeds "$SEEDS" --out-dir "runs/loco-$T"
    ) > "runs/loco-$T.log" 2>&1 &
done
wait
bash scripts/merge_locomotion.sh
