#!/usr/bin/env python
"""The paper's two figures from the results files in leaderboard/results/ (PNG, matplotlib):
score vs number of inference demos K (files <method>-k<K>.json, K=200 also <method>.json) and
score vs number of proxy tasks M (files <method>-m<M>.json). Entries without files are left out.

    python scripts/plots.py
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
BOARD = ROOT / "leaderboard" / "results"
OUT = ROOT / "docs" / "figures"


def curves(letter: str, full_value: int) -> dict[tuple[str, str], list[tuple[int, float, float, int]]]:
    """(method, task) -> [(K or M, mean, std, seeds)] from the files that vary that setting.

    Each curve uses only the seeds that every one of its points holds (a setting swept on 2 seeds
    beside Table 1's 10 would otherwise compare different seed sets)."""
    scores: dict[tuple[str, str], dict[int, dict[int, float]]] = {}
    for path in sorted(BOARD.glob("*.json")):
        m = re.fullmatch(rf"(.+)-{letter}(\d+)", path.stem)
        method, value = (m.group(1), int(m.group(2))) if m else (path.stem, full_value)
        results = json.loads(path.read_text())
        settings = results["config"]["settings"]
        if m is None and settings.get("num_demos" if letter == "k" else "num_proxy") not in (None, full_value):
            continue
        for run in results["runs"]:
            if run["status"] == "ok" and run.get("score") is not None:
                key = (method, run["task"].split("/")[1])
                scores.setdefault(key, {}).setdefault(value, {})[run["seed"]] = run["score"]
    points: dict[tuple[str, str], list[tuple[int, float, float, int]]] = {}
    for key, by_value in scores.items():
        common = set.intersection(*(set(s) for s in by_value.values()))
        if len(by_value) > 1 and common:
            points[key] = sorted((value, float(np.mean([s[i] for i in common])),
                                  float(np.std([s[i] for i in common])), len(common))
                                 for value, s in by_value.items())
    return points


def self_demo_score(task: str) -> float | None:
    for name in ("self-demo-k200", "self-demo-locomotion"):
        path = BOARD / f"{name}.json"
        if path.exists():
            row = json.loads(path.read_text())["summary"].get(f"xDIO/{task}")
            if row and "mean" in row:
                return row["mean"]
    return None


def plot(letter: str, full_value: int, xlabel: str, name: str) -> Path | None:
    data = curves(letter, full_value)
    if not data:
        return None
    tasks = sorted({t for _, t in data})
    fig, axes = plt.subplots(1, len(tasks), figsize=(4 * len(tasks), 3.2), squeeze=False)
    for ax, task in zip(axes[0], tasks):
        for (method, t), pts in sorted(data.items()):
            if t != task:
                continue
            x, y, e, n = zip(*pts)
            ax.errorbar(x, y, yerr=e, marker="o", capsize=3, label=f"{method} (seeds: {n[0]})")
        lowest = min(y - e for pts in (v for (m, t), v in data.items() if t == task) for _, y, e, _ in pts)
        ax.set_ylim(min(-0.1, lowest - 0.05), 1.1)  # the 0 (random) to 1 (expert) scale, always
        ax.set_xscale("log" if letter == "k" else "linear")  # before the ticks: it resets them
        if letter == "m":
            # self-demo uses no proxy data, so M does not change it: drawn as a line, not a curve
            oracle = self_demo_score(task)
            if oracle is not None:
                ax.axhline(oracle, color="black", ls="--", lw=1, label="self-demo")
            ax.set_xticks(range(1, full_value + 1))
        ax.set_title(task)
        ax.set_xlabel(xlabel)
        ax.axhline(1.0, color="grey", lw=0.5)
        ax.set_ylabel("normalised score")
        ax.legend(fontsize=7)
    fig.tight_layout()
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / name
    fig.savefig(path, dpi=120)
    return path


if __name__ == "__main__":
    for args in (("k", 200, "inference demos K", "score_vs_num_demos.png"),
                 ("m", 4, "proxy tasks M", "score_vs_num_proxy.png")):
        print(plot(*args))
