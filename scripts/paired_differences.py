#!/usr/bin/env python
"""Paired seed-by-seed comparison of two leaderboard entries on one task: the mean per-seed score
difference A − B over the seeds both hold (same seed: same demos, same inverse models), its 95 %
bootstrap interval (10 000 resamples of the seeds, resampling seed 0) and on how many seeds A wins.

    python scripts/paired_differences.py xdio cyclegan --task M-R2R
    python scripts/paired_differences.py xdio-no-mi xdio --task M-R2R
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from xdio_bench.evaluation.results import ResultsError, load_results
from xdio_bench.evaluation.stats import stratified_bootstrap_ci

BOARD = Path(__file__).resolve().parent.parent / "leaderboard" / "results"


def per_seed_scores(entry: str, task: str) -> dict[int, float]:
    path = BOARD / f"{entry}.json"
    if not path.exists():
        raise SystemExit(f"{path}: no such leaderboard entry")
    try:
        runs = load_results(path)["runs"]
    except ResultsError as err:
        raise SystemExit(str(err)) from None
    return {r["seed"]: r["score"] for r in runs if r["task"] == f"xDIO/{task}-v0" and r["status"] == "ok"}


def paired_difference(a: dict[int, float], b: dict[int, float], n_resamples: int = 10_000,
                      seed: int = 0) -> dict[str, float]:
    seeds = sorted(set(a) & set(b))
    if not seeds:
        raise SystemExit("the two entries share no seed on this task")
    diff = np.array([a[s] - b[s] for s in seeds])
    lo, hi = stratified_bootstrap_ci(diff, np.mean, n_resamples, seed=seed)
    return {"n_seeds": len(seeds), "mean": float(diff.mean()), "ci_low": float(lo), "ci_high": float(hi),
            "wins": int((diff > 0).sum())}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--task", required=True, help="e.g. M-R2R")
    args = parser.parse_args()
    d = paired_difference(per_seed_scores(args.a, args.task), per_seed_scores(args.b, args.task))
    print(f"{args.task}: {args.a} − {args.b} = {d['mean']:+.3f} [{d['ci_low']:+.3f}, {d['ci_high']:+.3f}] "
          f"({args.a} better on {d['wins']}/{d['n_seeds']} seeds)")


if __name__ == "__main__":
    main()
