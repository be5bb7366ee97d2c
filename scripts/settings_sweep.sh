#!/usr/bin/env bash
# The paper's two figures on M-R2R: score vs inference demos K (5, 20; 200 is the main entry) and
# vs proxy tasks M (1, 2, 3; 4 is the main entry), for CCA, IF and xDIO (SEEDS, default 10).
# Writes <method>-k<K>.json / <method>-m<M>.json. Two processes side by side (CCA and IF; xDIO),
# each writing its own methods' files, in rounds of one seed more for every setting, so a sweep
# cut off anywhere leaves equal seeds (± the round in progress). Resumable: rerun to continue;
# finished runs are skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS=${SEEDS:-10}
for methods in "--method cca --method if" "--method xdio"; do
    ( for N in $(seq 1 "$SEEDS"); do
          for s in "--num-proxy 1" "--num-proxy 2" "--num-demos 5" "--num-demos 20" "--num-proxy 3"; do
              xdio-bench sweep $methods --task M-R2R $s --seeds "$N" --out-dir leaderboard/results
          done
      done ) &
done
wait
