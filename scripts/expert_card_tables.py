"""Print the Markdown tables of docs/experts_locomotion.md from docs/measurements and the manifest.

python scripts/expert_card_tables.py Ant4 Ant6 HalfCheetah
"""

import json
import sys
from pathlib import Path

from xdio_bench.data.store import load_manifest, load_references

M = Path("docs/measurements")
ORDER = ["arc-0", "arc-90", "arc-180", "arc-270", "arc-45", "arc-135", "arc-225", "arc-315"]
print(
    "| domain | task | split | success (noise 0) | mean return | steps to goal | success (demo noise 0.1) | mean return | steps to goal | random: mean return | random: success |"
)
print("|---|---|---|---|---|---|---|---|---|---|---|")
for d in sys.argv[1:]:
    try:
        a = json.load(open(M / f"expert-{d}-noise0.0.json"))["tasks"]
        b = json.load(open(M / f"expert-{d}-noise0.1.json"))["tasks"]
        r = json.load(open(M / f"random-{d}.json"))
        r = r.get("tasks", r)  # `xdio-bench experts evaluate --random --out` nests the tables under "tasks"
    except FileNotFoundError as e:
        print(f"<!-- {d}: {e} -->")
        continue
    for t in ORDER:
        split = "proxy" if t in ORDER[:4] else "inference"
        print(
            f"| {d} | {t} | {split} | {a[t]['success_rate']:.0%} | {a[t]['mean_return']:.1f} | {a[t]['mean_steps_to_goal']:.1f} "
            f"| {b[t]['success_rate']:.0%} | {b[t]['mean_return']:.1f} | {b[t]['mean_steps_to_goal']:.1f} "
            f"| {r[t]['mean_return']:.1f} | {r[t]['success_rate']:.0%} |"
        )
print()
m = load_manifest()["files"]
print("| file | bytes | trajectories | attempts | length mean | min | max |")
print("|---|---|---|---|---|---|---|")
tot = 0
for k in sorted(m):
    if k.split("/")[0] in sys.argv[1:]:
        e = m[k]
        tot += e["bytes"]
        print(
            f"| {k} | {e['bytes']:,} | {e['n_trajectories']} | {e['attempts']} | {e['length_mean']:.1f} | {e['length_min']} | {e['length_max']} |"
        )
print(f"\nlocomotion total: {tot:,} B; all shipped data: {sum(e['bytes'] for e in m.values()):,} B")
refs = load_references()["tasks"]
for tid in ("xDIO/M-A2A-v0", "xDIO/M-A2C-v0"):
    for s, v in refs.get(tid, {}).items():
        print(
            f"| {tid} | {s} | {v['agent_domain']} | {v['domain_task']} | {v['random']['mean_return']:.1f} | {v['random']['success_rate']:.0%} | {v['expert']['mean_return']:.1f} | {v['expert']['success_rate']:.0%} |"
        )
