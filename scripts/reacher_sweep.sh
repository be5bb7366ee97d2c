#!/usr/bin/env bash
# Table 1 on the reacher tasks: references and baselines. Each sweep is one process, so the
# inverse dynamics models are trained once per seed and shared by its methods. Resumable: rerun
# to continue; finished runs are skipped. The second sweep runs at lower priority beside the first.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p runs
SEEDS=${SEEDS:-10}
TASKS="--task V-R2R --task V-R2W --task D-R2R --task M-R2R"
xdio-bench sweep --method moment-matching --method identity --method cca --method xdio \
    $TASKS --seeds "$SEEDS" --out-dir leaderboard/results > runs/sweep-a.log 2>&1 &
nice -n 10 xdio-bench sweep --method cyclegan --method if --method random \
    $TASKS --seeds "$SEEDS" --out-dir leaderboard/results > runs/sweep-b.log 2>&1 &
wait
