#!/usr/bin/env bash
# M-R2R, the reacher task that separates the methods, to SPEC §6's 10 seeds for Table 1's
# entries (the other reacher tasks stay at reacher_sweep.sh's 3 seeds: a no-learning reference
# solves them). One process, so the inverse dynamics models are trained once per seed and shared
# by the methods. Resumable: rerunning skips finished runs.
set -euo pipefail
cd "$(dirname "$0")/.."
xdio-bench sweep --method cca --method cyclegan --method if --method xdio --task M-R2R --seeds 10 \
    --out-dir leaderboard/results
xdio-bench sweep --method self-demo --task M-R2R --seeds 10 --num-demos 200 --out-dir leaderboard/results
