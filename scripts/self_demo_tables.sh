#!/usr/bin/env bash
# The self-demo tables of docs/results.md. K = 200 on every reacher task (10 seeds); K = 20 and 5
# on V-R2R and V-R2W (5 seeds; D-R2R and M-R2R share V-R2R's agent domain, hidden demos and
# seeds, so their self-demo runs are identical by construction: checked at K = 200). The
# locomotion self-demo runs (self-demo-locomotion.json) come from scripts/locomotion_sweep.sh.
# Resumable: rerunning skips finished runs.
set -euo pipefail
cd "$(dirname "$0")/.."
xdio-bench eval self-demo --task V-R2R --task D-R2R --task M-R2R --task V-R2W --seeds 10 --num-demos 200 \
    --out leaderboard/results/self-demo-k200.json
for k in 20 5; do
    xdio-bench eval self-demo --task V-R2R --task V-R2W --seeds 5 --num-demos "$k" \
        --out "leaderboard/results/self-demo-k$k.json"
done
