#!/usr/bin/env bash
# Table 2 (ablations) on M-R2R, the reacher task that no-learning references do not solve.
set -euo pipefail
cd "$(dirname "$0")/.."
xdio-bench sweep --method xdio-no-adaptation --method xdio-no-mi --method xdio-no-temporal \
    --task M-R2R --seeds "${SEEDS:-10}" --out-dir leaderboard/results
