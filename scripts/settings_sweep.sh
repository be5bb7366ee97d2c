#!/usr/bin/env bash
# The paper's two figures on M-R2R: score vs inference demos K (5, 20; 200 is the main entry) and
# vs proxy tasks M (1, 2, 3; 4 is the main entry), for CCA, IF and xDIO (SEEDS, default 2).
# Writes <method>-k<K>.json / <method>-m<M>.json; resumable.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEDS=${SEEDS:-2}
for s in "--num-proxy 1" "--num-proxy 2" "--num-demos 5" "--num-demos 20" "--num-proxy 3"; do
    xdio-bench sweep --method cca --method if --task M-R2R $s --seeds "$SEEDS" --out-dir leaderboard/results
done
for s in "--num-proxy 1" "--num-demos 5" "--num-proxy 2" "--num-demos 20" "--num-proxy 3"; do
    xdio-bench sweep --method xdio --task M-R2R $s --seeds "$SEEDS" --out-dir leaderboard/results
done
