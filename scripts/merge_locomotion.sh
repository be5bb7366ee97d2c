#!/usr/bin/env bash
# Merge the per-task locomotion results (runs/loco-*/) into the leaderboard entries: self-demo's
# into self-demo-locomotion.json, shared-parts' (M-A2A only) into its own entry, every other
# method's into its entry beside its reacher runs. A run in runs/ replaces the entry's run of the
# same task and seed; the entry's other runs stay (so a lost runs/ folder loses nothing merged),
# except those built from a since-rebuilt dataset (--drop-stale: they could not stand on the
# leaderboard; `xdio-bench merge` lists them, and scripts/rerun_task.sh reruns them).
set -euo pipefail
cd "$(dirname "$0")/.."
B=leaderboard/results
parts() { ls runs/loco-*/"$1".json 2>/dev/null || true; }
merge_into() {  # merge_into ENTRY METHOD: ENTRY's runs (if it exists), then METHOD's parts over them
    local entry=$1 method=$2 p
    p=$(parts "$method")
    [ -z "$p" ] && return 0  # nothing of this method was run: leave its entry alone
    if [ -f "$entry" ]; then
        xdio-bench merge "$entry" $p --later-wins --drop-stale --out "$entry"
    else
        xdio-bench merge $p --drop-stale --out "$entry"
    fi
}
merge_into "$B/self-demo-locomotion.json" self-demo
merge_into "$B/shared-parts.json" shared-parts
for m in cca xdio if cyclegan; do
    merge_into "$B/$m.json" "$m"
done
