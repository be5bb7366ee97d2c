"""Results files: every per-episode return, the configuration and the provenance, written
atomically after every run so that a killed evaluation loses no finished run and can resume.

Files are strict JSON (no NaN / Infinity tokens). Every write takes a lock beside the file (the
``filelock`` library) and merges what is on disk first, so two processes sharing one ``--out``
lose no run of each other's."""

from __future__ import annotations

import datetime as _dt
import json
import platform
import re
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
from filelock import FileLock

import xdio_bench
from xdio_bench._io import atomic_write_json, git_commit, read_json, sha256_file
from xdio_bench.data.store import REFERENCES, data_root
from xdio_bench.evaluation.protocol import RunResult
from xdio_bench.evaluation.stats import summarise
from xdio_bench.seeding import cpu_capability

FORMAT = "xdio-bench-results-v1"


class ResultsError(ValueError):
    """A results file that cannot be read or resumed."""


def normalise(obj: Any) -> Any:
    """``obj`` as it reads back from JSON (tuples become lists, keys strings): settings are
    compared in this form, so a file written with ``--config`` list values can be resumed."""
    return json.loads(json.dumps(obj))


def setting_of(results: dict[str, Any]) -> tuple[Any, Any, Any]:
    """(method, method spec, settings in JSON form) of a results file: two files (or a file and
    a run about to be added) hold the same entry exactly when these are equal. The spec counts:
    two methods may share a ``name`` and not their code."""
    return (results.get("method"), results.get("method_spec"), normalise(results.get("config", {}).get("settings")))


def safe_name(name: str) -> str:
    """A file-name slug of a method name (``pkg.mod:Cls``, ``a/b``): lower-case letters, digits,
    ``.``, ``_`` and ``-`` only, never a path."""
    slug = re.sub(r"[^a-z0-9._-]+", "-", name.lower()).strip("-.") or "method"
    return slug.replace("..", ".")


def lock_for(path: Path) -> FileLock:
    """The lock every writer of ``path`` holds while it reads, merges and rewrites it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return FileLock(str(path.with_name(f".{path.name}.lock")), timeout=600)


def provenance() -> dict[str, Any]:
    import gymnasium
    import mujoco
    import torch

    return {
        "package_version": xdio_bench.__version__,
        "git_commit": git_commit(),
        "python": platform.python_version(),
        "platform": platform.platform(),
        "numpy": np.__version__,
        "torch": torch.__version__,
        "mujoco": mujoco.__version__,
        "gymnasium": gymnasium.__version__,
        "cpu_capability": cpu_capability(),
        "references_sha256": sha256_file(data_root() / REFERENCES),
    }


def summarise_runs(runs: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per task: score statistics over the finished seeds, success rate, map error, failures."""
    summary: dict[str, dict[str, Any]] = {}
    for task in sorted({r["task"] for r in runs}):
        ok = [r for r in runs if r["task"] == task and r["status"] == "ok"]
        failed = [r for r in runs if r["task"] == task and r["status"] != "ok"]
        row: dict[str, Any] = {"n_failed": len(failed)}
        if ok:
            splits = list(ok[0]["inference"])
            scores = np.array([[r["inference"][s]["score"] for s in splits] for r in ok])
            row.update(summarise(scores))
            row["success_rate"] = float(np.mean([r["success_rate"] for r in ok]))
            if all(r.get("progress") is not None for r in ok):
                # the graded measure: older runs have none, and then the summary has no key
                row["progress"] = float(np.mean([r["progress"] for r in ok]))
            errors = [r["map_error"] for r in ok if r["map_error"] is not None]
            row["map_error"] = float(np.mean(errors)) if errors else None
            row["fit_seconds"] = float(np.mean([r["fit_seconds"] for r in ok]))
        summary[task] = row
    return summary


def new_results(method: str, method_spec: str, config: dict[str, Any]) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "method": method,
        "method_spec": method_spec,
        "config": config,
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "provenance": provenance(),
        "dataset_hashes": {},
        "runs": [],
        "summary": {},
    }


def load_results(path: Path) -> dict[str, Any]:
    try:
        results = read_json(path, strict=True)
    except (OSError, ValueError) as e:
        raise ResultsError(f"{path}: not a readable results file ({e})") from None
    if not isinstance(results, dict) or results.get("format") != FORMAT:
        raise ResultsError(f"{path}: not an {FORMAT} file")
    return results


def add_run(results: dict[str, Any], run: RunResult | None, path: Path) -> None:
    """Add one run (or none: just write), refresh the summary, and rewrite the file atomically.

    Under the file's lock, the runs another process has written to ``path`` since are merged in
    first (``results`` is updated in place), so parallel writers to one file lose nothing."""
    with lock_for(path):
        if Path(path).exists():
            on_disk = load_results(path)
            if setting_of(on_disk) != setting_of(results):
                raise ResultsError(
                    f"{path}: now holds results of another configuration ({on_disk.get('method')}); not overwritten"
                )
            ours = {(r["task"], r["seed"]) for r in results["runs"]}
            results["runs"] += [r for r in on_disk["runs"] if (r["task"], r["seed"]) not in ours]
            for task, bco in on_disk["config"].get("bco", {}).items():
                results["config"]["bco"].setdefault(task, bco)
            results["dataset_hashes"] = {**on_disk.get("dataset_hashes", {}), **results["dataset_hashes"]}
        if run is not None:
            results["runs"] = [r for r in results["runs"] if (r["task"], r["seed"]) != (run.task, run.seed)]
            results["runs"].append(asdict(run))
            results["dataset_hashes"].update(run.dataset_hashes)
        results["runs"].sort(key=lambda r: (r["task"], r["seed"]))
        results["summary"] = summarise_runs(results["runs"])
        results["updated"] = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
        atomic_write_json(path, results, strict=True)


def finished(results: dict[str, Any], current_hashes: dict[str, str] | None = None) -> set[tuple[str, int]]:
    """(task id, seed) of the runs that completed (failed runs are retried on resume).

    With ``current_hashes`` (file key -> sha256 of the data now installed), a run built from a
    file whose hash has changed since (a rebuilt dataset) is stale and is not counted: resuming
    reruns it instead of mixing old-data and new-data runs in one file."""
    return {
        (r["task"], r["seed"])
        for r in results["runs"]
        if r["status"] == "ok" and (current_hashes is None or not stale(r, current_hashes))
    }


def stale(run: dict[str, Any], current_hashes: dict[str, str]) -> bool:
    """Whether ``run`` was built from a dataset file whose hash is not ``current_hashes``'."""
    return any(current_hashes.get(k) != v for k, v in run.get("dataset_hashes", {}).items())


def provenance_by_run(results: dict[str, Any], where: Any = "results") -> dict[tuple[str, int], dict[str, Any]]:
    """(task id, seed) -> the provenance its run was made under, where ``results`` records it
    (``run_provenance``: written by ``collect``, kept by ``merge``; absent in older files)."""
    groups = results.get("run_provenance", [])
    by_run: dict[tuple[str, int], dict[str, Any]] = {}
    try:
        for group in groups:
            for task, seed in group["runs"]:
                if not isinstance(task, str) or not isinstance(seed, int) or not isinstance(group["provenance"], dict):
                    raise TypeError
                by_run[(task, seed)] = group["provenance"]
    except (TypeError, KeyError, ValueError):
        raise ResultsError(
            f"{where}: run_provenance is not a list of {{provenance, runs: [[task, seed], ...]}}"
        ) from None
    return by_run


def grouped_provenance(by_run: dict[tuple[str, int], dict[str, Any]]) -> list[dict[str, Any]]:
    """``run_provenance``'s form of ``by_run``: one group per distinct provenance, its runs sorted."""
    groups: dict[str, list[list[Any]]] = {}
    for (task, seed), prov in sorted(by_run.items()):
        groups.setdefault(json.dumps(prov, sort_keys=True), []).append([task, seed])
    return [{"provenance": json.loads(p), "runs": runs} for p, runs in groups.items()]
