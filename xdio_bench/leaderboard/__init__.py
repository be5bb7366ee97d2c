"""Leaderboard entries: validated results files, and the table generated from them.

``xdio-bench submit FILE`` checks a results file (format, provenance, dataset hashes against the
current manifest, summaries recomputed from the per-episode returns) and copies it into
``leaderboard/results/``; ``xdio-bench leaderboard`` renders every entry into one table.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path
from typing import Any

from xdio_bench.data.store import installed_hashes
from xdio_bench.evaluation.results import ResultsError, load_results, summarise_runs
from xdio_bench.tasks import TASKS

# Where a no-learning reference scores within this much of self-demo, the task does not test
# correspondence learning (SPEC §6), and the table says so beside it.
TRIVIAL_MARGIN = 0.05
# The references that learn nothing (xdio_bench/references.py): where one of them comes within
# TRIVIAL_MARGIN of self-demo, the task does not test correspondence learning.
NO_LEARNING_REFERENCES = ("identity", "moment-matching", "shared-parts")


def validate(path: Path) -> dict[str, Any]:
    """Load a results file and check it can stand on the leaderboard; raise ResultsError if not."""
    results = load_results(path)
    for key in ("method", "provenance", "runs", "dataset_hashes", "config"):
        if key not in results:
            raise ResultsError(f"{path}: no {key!r}")
    for key in ("package_version", "git_commit"):
        if key not in results["provenance"]:
            raise ResultsError(f"{path}: provenance lacks {key!r}")
    shipped = installed_hashes()

    def unshipped(hashes: dict[str, str]) -> str | None:
        """The first file key whose sha256 is not the shipped one."""
        return next((k for k, v in hashes.items() if shipped.get(k) != v), None)

    if (key := unshipped(results["dataset_hashes"])) is not None:
        raise ResultsError(f"{path}: dataset {key} is not the one this benchmark ships")
    for run in results["runs"]:
        if (key := unshipped(run.get("dataset_hashes", {}))) is not None:
            raise ResultsError(f"{path}: run {run['task']} seed {run['seed']} was built from a "
                               f"{key} that is not the one this benchmark ships (rerun it)")
        for split, row in run.get("inference", {}).items():
            if not row.get("returns") or not all(math.isfinite(r) for r in row["returns"]):
                raise ResultsError(f"{path}: run {run['task']} seed {run['seed']} {split} has no "
                                   "per-episode returns")
    recomputed = summarise_runs(results["runs"])
    for task, row in recomputed.items():
        claimed = results.get("summary", {}).get(task, {})
        if "mean" in row and abs(claimed.get("mean", math.nan) - row["mean"]) > 1e-9:
            raise ResultsError(f"{path}: summary of {task} does not follow from its runs")
    return results


def submit(path: Path, board: Path, name: str | None = None) -> Path:
    results = validate(path)
    target = board / f"{name or results['method']}.json"
    board.mkdir(parents=True, exist_ok=True)
    if target.resolve() != path.resolve():
        tmp = target.with_suffix(".json.tmp")
        shutil.copyfile(path, tmp)
        tmp.replace(target)
    return target


def collect(board: Path) -> dict[str, dict[str, Any]]:
    """Method entry name -> its results, for every valid entry in ``board``."""
    return {p.stem: validate(p) for p in sorted(board.glob("*.json"))}


def trivial_tasks(entries: dict[str, dict[str, Any]]) -> dict[str, str]:
    """Tasks where a no-learning reference comes within TRIVIAL_MARGIN of self-demo."""
    out = {}
    # self-demo with every demo (K unset, or the full 200), over all its entries' tasks.
    oracle = {task: row for e in entries.values() if e["method"] == "self-demo"
              and e["config"]["settings"].get("num_demos") in (None, 200)
              for task, row in e["summary"].items()}
    for entry in entries.values():
        if entry["method"] not in NO_LEARNING_REFERENCES:
            continue
        for task, row in entry["summary"].items():
            top = oracle.get(task, {}).get("mean")
            if "mean" in row and top is not None and row["mean"] >= top - TRIVIAL_MARGIN:
                out[task] = entry["method"]
    return out


def is_default_setting(entry: dict[str, Any]) -> bool:
    """Whether an entry ran the protocol's own setting (every demo, every proxy task, plain BCO,
    no overrides): only those are ranked together; the others are the figures' variations."""
    settings = entry["config"].get("settings", {})
    return (settings.get("num_demos") in (None, 200) and settings.get("num_proxy") in (None, 4)
            and not settings.get("alpha_iterations") and not settings.get("overrides"))


def _variation(entry: dict[str, Any]) -> str:
    settings = entry["config"].get("settings", {})
    parts = [f"{label}={settings[key]}" for key, label in
             (("num_demos", "K"), ("num_proxy", "M"), ("alpha_iterations", "BCO(α)"))
             if settings.get(key) not in (None, 0, 200) and not (key == "num_proxy" and settings[key] == 4)]
    if settings.get("overrides"):
        parts.append("overrides " + ", ".join(f"{k}={v}" for k, v in sorted(settings["overrides"].items())))
    return ", ".join(parts)


def render_markdown(entries: dict[str, dict[str, Any]]) -> str:
    main = {n: e for n, e in entries.items() if is_default_setting(e)}
    other = {n: e for n, e in entries.items() if not is_default_setting(e)}
    lines = _table(main, trivial_tasks(entries))
    if other:
        lines += ["", "Other settings (the figures' variations of K and M; not ranked with the table above):", ""]
        lines += _table(other, {}, label=True)
    return "\n".join(lines) + "\n"


def _table(entries: dict[str, dict[str, Any]], trivial: dict[str, str], label: bool = False) -> list[str]:
    tasks = [t.env_id for t in TASKS.values()]
    lines = ["| entry | " + " | ".join(t.split("/")[1] + (" †" if t in trivial else "") for t in tasks) + " |",
             "|---|" + "---|" * len(tasks)]
    for name, entry in entries.items():
        cells = []
        for task in tasks:
            row = entry["summary"].get(task)
            if not row or "mean" not in row:
                cells.append("n/a" if row else "")
                continue
            cell = f"{row['mean']:.2f} ± {row['std']:.2f} ({row['success_rate']:.0%}, n={row['n_seeds']})"
            if row.get("map_error") is not None:
                cell += f", {100 * row['map_error']:.1f} cm"
            cells.append(cell)
        title = f"{entry['method']} ({_variation(entry)})" if label else name
        lines.append(f"| {title} | " + " | ".join(cells) + " |")
    if label:
        return lines
    lines.append("")
    lines.append("Cells: normalised score mean ± std over seeds (success rate, number of seeds), and the "
                 "map's ground-truth error where one exists (fingertip for the arms, torso for the ants).")
    for task, method in sorted(trivial.items()):
        lines.append(f"† {task.split('/')[1]}: `{method}` (no learning) scores within {TRIVIAL_MARGIN} of "
                     "self-demo — this task does not test correspondence learning.")
    return lines
