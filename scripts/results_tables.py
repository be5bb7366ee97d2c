#!/usr/bin/env python
"""Render the measured tables of docs/results.md from the results files in leaderboard/results/.

    python scripts/results_tables.py > docs/results_tables.md
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

BOARD = Path(__file__).resolve().parent.parent / "leaderboard" / "results"
TASKS = ["V-R2R", "V-R2W", "D-R2R", "M-R2R", "M-A2A", "M-A2C"]
# SPEC §6: the paper's Table 1 (normalised by expert).
PAPER = {
    "xdio": [0.95, 0.93, 0.99, 0.96, 0.78, 1.00],
    "if": [0.32, 0.57, 0.48, 0.61, 0.09, 0.00],
    "cca": [0.16, 0.86, 0.47, 0.16, 0.30, 0.75],
    "cyclegan": [0.17, 0.72, 0.13, 0.12, 0.22, 0.80],
}


def load(name: str) -> dict | None:
    """An entry's results; self-demo's main row merges its reacher (K = 200) and locomotion files."""
    if name == "self-demo":
        parts = [load(n) for n in ("self-demo-k200", "self-demo-locomotion")]
        parts = [p for p in parts if p]
        return {"summary": {k: v for p in parts for k, v in p["summary"].items()}} if parts else None
    path = BOARD / f"{name}.json"
    return json.loads(path.read_text()) if path.exists() else None


def cell(entry: dict | None, task: str, what: str = "score") -> str:
    if entry is None:
        return "—"
    row = entry["summary"].get(f"xDIO/{task}-v0")
    if row is None:
        return "—"
    if "mean" not in row:
        return "n/a"
    if what == "score":
        return f"{row['mean']:.3f} ± {row['std']:.3f} (n={row['n_seeds']})"
    if what == "iqm":
        return f"{row['iqm']:.3f} [{row['iqm_ci_low']:.3f}, {row['iqm_ci_high']:.3f}]"
    if what == "success":
        return f"{row['success_rate']:.0%}"
    if what == "map":
        return f"{100 * row['map_error']:.2f}" if row.get("map_error") is not None else "—"
    if what == "fit":
        return f"{row['fit_seconds']:.1f}"
    raise ValueError(what)


def table(title: str, rows: list[tuple[str, dict | None]], what: str, paper: bool = False) -> str:
    out = [f"### {title}", "", "| entry | " + " | ".join(TASKS) + " |", "|---|" + "---|" * len(TASKS)]
    for name, entry in rows:
        out.append(f"| {name} | " + " | ".join(cell(entry, t, what) for t in TASKS) + " |")
        if paper and name in PAPER:
            out.append(f"| {name} (paper) | " + " | ".join(f"{v:.2f}" for v in PAPER[name]) + " |")
    return "\n".join(out) + "\n"


def sweep_times() -> str:
    """Wall time of every run in every results file (each run's total_seconds: data, fit, BCO,
    evaluation), summed per file: what the sweeps cost on the machine that ran them."""
    out = ["### Sweep time (sum of the runs' wall time per results file)", "",
           "| results file | runs | hours | mean minutes per run |", "|---|---|---|---|"]
    total = 0.0
    for path in sorted(BOARD.glob("*.json")):
        runs = [r for r in json.loads(path.read_text())["runs"] if r.get("total_seconds")]
        seconds = sum(r["total_seconds"] for r in runs)
        total += seconds
        if runs:
            out.append(f"| {path.name} | {len(runs)} | {seconds / 3600:.2f} | {seconds / 60 / len(runs):.1f} |")
    out.append(f"| all | | {total / 3600:.2f} | |")
    return "\n".join(out) + "\n"


def settings_table(task: str, methods: list[str]) -> str:
    """Score on ``task`` vs inference demos K and proxy tasks M (the two figures' numbers); the
    full setting (K = 200, M = 4) is the method's main entry."""
    columns = [("K=5", "-k5"), ("K=20", "-k20"), ("K=200", ""), ("M=1", "-m1"), ("M=2", "-m2"),
               ("M=3", "-m3"), ("M=4", "")]
    out = [f"### {task}: score vs inference demos K and proxy tasks M", "",
           "| entry | " + " | ".join(c for c, _ in columns) + " |", "|---|" + "---|" * len(columns)]
    for method in methods:
        cells = []
        for _, suffix in columns:
            name = method + suffix if suffix or method != "self-demo" else "self-demo-k200"
            cells.append(cell(load(name), task))
        out.append(f"| {method} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def main() -> None:
    entries = ["self-demo", "identity", "moment-matching", "shared-parts", "random", "xdio", "cca", "if", "cyclegan",
               "xdio-no-adaptation", "xdio-no-mi", "xdio-no-temporal"]
    rows = [(n, load(n)) for n in entries]
    rows = [(n, e) for n, e in rows if e is not None]
    print(table("Normalised score, mean ± std over seeds", rows, "score", paper=True))
    print(table("IQM [95 % stratified bootstrap CI]", rows, "iqm"))
    print(table("Success rate", rows, "success"))
    print(table("Map error (cm; fingertip for the arms, torso for the ants)", rows, "map"))
    print(table("Fit time per task-seed (s)", rows, "fit"))
    print(sweep_times())
    print(settings_table("M-R2R", ["self-demo", "xdio", "cca", "if"]))
    demos = [(f"self-demo K={k}", load(f"self-demo-k{k}")) for k in (200, 20, 5)]
    print(table("self-demo vs number of inference demos K", [d for d in demos if d[1]], "score"))
    print(table("self-demo success vs K", [d for d in demos if d[1]], "success"))


if __name__ == "__main__":
    sys.exit(main())
