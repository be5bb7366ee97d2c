#!/usr/bin/env bash
# Merge the per-task locomotion results (runs/loco-*/) into the leaderboard entries: self-demo's
# into self-demo-locomotion.json, shared-parts' (M-A2A only) into its own entry, every other
# method's into its entry beside its reacher runs (a run in runs/ replaces the entry's run of the
# same task and seed).
set -euo pipefail
cd "$(dirname "$0")/.."
B=leaderboard/results
parts() { ls runs/loco-*/"$1".json 2>/dev/null || true; }
xdio-bench merge $(parts self-demo) --out "$B/self-demo-locomotion.json"
p=$(parts shared-parts)
[ -n "$p" ] && xdio-bench merge $p --out "$B/shared-parts.json"
for m in cca xdio if cyclegan; do
    p=$(parts "$m")
    [ -n "$p" ] && xdio-bench merge "$B/$m.json" $p --later-wins --out "$B/$m.json"
done
