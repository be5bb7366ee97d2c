#!/usr/bin/env python
"""How far the inference demos' torso positions lie from every proxy state of the same domain.

A map learned from proxy data sees torso (x, y) only near the proxy arcs' radii (0°, 90°, 180°,
270°); the inference arcs (45°, …) run along the diagonals. This prints, per domain of a task,
the distance from each inference state's (x, y) to the nearest proxy state's (percentiles, m).

    python scripts/support_gap.py M-A2A
"""

from __future__ import annotations

import sys

import numpy as np
from scipy.spatial import cKDTree

from xdio_bench.evaluation.problem import build_problem


def main(task: str) -> None:
    problem, hidden = build_problem(task, seed=0)
    sides = {
        "expert": (problem.expert_proxy, problem.expert_inference, problem.expert_structure),
        "agent": (problem.agent_proxy, hidden.agent_inference, problem.agent_structure),
    }
    print(f"{problem.task}: distance (m) from an inference state's torso (x, y) to the nearest proxy state's")
    print("| domain side | states | p10 | median | p90 | max | share > 0.5 m |")
    print("|---|---|---|---|---|---|---|")
    for side, (proxy, inference, structure) in sides.items():
        if structure.names[:2] != ("torso_x", "torso_y"):
            print(f"| {side} | (no torso x, y in its state) | | | | | |")
            continue
        tree = cKDTree(np.concatenate([t[:, :2] for ts in proxy.values() for t in ts]))
        query = np.concatenate([t[:, :2] for ts in inference.values() for t in ts])
        d, _ = tree.query(query)
        p10, p50, p90 = np.percentile(d, [10, 50, 90])
        print(f"| {side} | {len(d)} | {p10:.2f} | {p50:.2f} | {p90:.2f} | {d.max():.2f} | {np.mean(d > 0.5):.0%} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "M-A2A")
