"""Estimate of the reference suite's cost after a speed-up, from the shipped runs' own timings.

Not part of the product (docs/sweeps.md, "A cheaper suite"). Each shipped run records
``fit_seconds`` (the method's own fit) and ``total_seconds``; the rest, total - fit, is the
benchmark's imitation step (exploration + inverse model when that process had not fitted it yet,
the BC fits, evaluation). Per run family (reacher / locomotion task) the two parts are scaled by
measured after/before ratios, and the inverse models, fitted once per (agent, seed) after the
change, are added back at their measured cost:

    python scripts/suite_estimate.py --fit xdio:locomotion=0.88 --fit cyclegan:locomotion=0.88 \\
        --imitation reacher=0.42 --imitation locomotion=0.54 \\
        --inverse reacher=8.3 --inverse locomotion=98

``--fit M:F=R``: the method fit's ratio for entries of method M (and its -k5, -m2, ablation
files) on family F's tasks; unlisted ones keep 1.0. ``--imitation F=R``: the imitation step's ratio in family F.
``--inverse F=S``: seconds to explore and fit one inverse model of family F after the change.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SEEDS_PER_AGENT = 10  # every shipped entry runs seeds 0-9 (self-demo-k5/k20: 0-4, a subset)
AGENTS = {"reacher": 1, "locomotion": 2}  # Reacher2; Ant4 (M-A2A) and HalfCheetah (M-A2C)


def pairs(values: list[str]) -> dict[str, float]:
    return {k: float(v) for k, v in (item.split("=") for item in values)}


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--fit", action="append", default=[])
    p.add_argument("--imitation", action="append", default=[])
    p.add_argument("--inverse", action="append", default=[])
    p.add_argument("--board", default=str(ROOT / "leaderboard" / "results"))
    args = p.parse_args()
    fit, imitation, inverse = pairs(args.fit), pairs(args.imitation), pairs(args.inverse)
    methods = {k.split(":")[0] for k in fit}
    before = after = 0.0
    print("| results file | runs | hours before | hours after (estimate) |\n|---|---|---|---|")
    for path in sorted(Path(args.board).glob("*.json")):
        results = json.loads(path.read_text())
        method = results["method"]
        base = next(
            (m for m in sorted(methods, key=len, reverse=True) if method == m or method.startswith(m + "-")), None
        )
        b = a = 0.0
        for run in results["runs"]:
            total, own = run.get("total_seconds") or 0.0, run.get("fit_seconds") or 0.0
            family = "locomotion" if run["task"].startswith("xDIO/M-A2") else "reacher"
            b += total
            a += own * fit.get(f"{base}:{family}", 1.0) + (total - own) * imitation.get(family, 1.0)
        before, after = before + b, after + a
        print(f"| {path.name} | {len(results['runs'])} | {b / 3600:.2f} | {a / 3600:.2f} |")
    once = sum(SEEDS_PER_AGENT * n * inverse.get(f, 0.0) for f, n in AGENTS.items())
    after += once
    print(f"| inverse models, fitted once each | {SEEDS_PER_AGENT * sum(AGENTS.values())} | | {once / 3600:.2f} |")
    print(f"| all | | {before / 3600:.2f} | {after / 3600:.2f} |")
    print(
        f"\nratio after/before {after / before:.2f}; on 2 workers (x1.08 for two runs side by side, "
        f"docs/sweeps.md): {before / 3600 / 2 * 1.08:.1f} h -> {after / 3600 / 2 * 1.08:.1f} h wall"
    )


if __name__ == "__main__":
    main()
