"""The run store: one JSON file per finished run, keyed by (method spec, task, seed, settings
hash), at ``STORE/runs/<method>/<task>/<settings hash>/seed-<n>.json``.

Each file is written atomically (temp file in the same folder + ``os.replace``), so a reader
sees a whole run or none, and distinct runs never share a file: any number of processes or
machines (on one shared file system) can write into one store without losing a run, and the
same run written twice leaves one file (the later copy). A sweep skips the runs stored here.

``STORE/inverse/`` holds the inverse dynamics models the runs share (one per agent domain, seed
and BCO budgets; xdio_bench.evaluation.inverse_store): a cache, rebuilt on demand.
"""

from __future__ import annotations

import datetime as _dt
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from xdio_bench._io import atomic_write_json, read_json
from xdio_bench.experiments.suites import Unit, make_unit, method_slug, settings_hash

FORMAT = "xdio-bench-run-v1"
# Runs that need no rerun: "failed" (a map that raised, a NaN) is retried by the next sweep.
DONE_STATUSES = ("ok", "not-applicable")


class StoreError(ValueError):
    """A store path that is not a folder, or a stored run that cannot be read."""


@dataclass(frozen=True)
class StoredRun:
    """One stored run: its key fields, the per-run dict of a results file, and how it was made."""

    path: Path
    method: str  # the method spec (what ``--method`` was given)
    method_name: str  # the method's own ``name``
    task: str  # short task name
    seed: int
    settings: dict[str, Any]
    run: dict[str, Any]  # dataclasses.asdict(RunResult), as in a results file's "runs"
    bco: dict[str, Any]
    provenance: dict[str, Any]

    @property
    def key(self) -> tuple[str, str, int, str]:
        return (self.method, self.task, self.seed, settings_hash(self.settings))

    def stale(self, current_hashes: dict[str, str]) -> bool:
        """Built from a dataset file whose sha256 is not the installed one (rebuilt since)."""
        return any(current_hashes.get(k) != v for k, v in self.run.get("dataset_hashes", {}).items())

    def unit(self) -> Unit:
        return make_unit(self.method, self.task, self.seed, self.settings)

    def done(self, current_hashes: dict[str, str]) -> bool:
        return self.run.get("status") in DONE_STATUSES and not self.stale(current_hashes)


class RunStore:
    """A folder of stored runs (created on first write)."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        if self.root.exists() and not self.root.is_dir():
            raise StoreError(f"store {self.root} is a file, not a folder")
        if (self.root / "runs").exists() and not (self.root / "runs").is_dir():
            raise StoreError(f"store {self.root}: {self.root / 'runs'} is a file, not a folder")

    @property
    def inverse_root(self) -> Path:
        """Where the runs' inverse models are kept (xdio_bench.evaluation.inverse_store), absolute:
        Ray workers may run in another working folder. Rebuilt on demand, so safe to delete."""
        return self.root.resolve() / "inverse"

    def path(self, unit: Unit) -> Path:
        return self.root / "runs" / method_slug(unit.method) / unit.task / unit.settings_hash / f"seed-{unit.seed}.json"

    def get(self, unit: Unit) -> StoredRun | None:
        """The stored run of ``unit``, or None. Its path is the method spec's slug: where two
        specs share one (``pkg.mod:Cls`` and an entry point ``pkg.mod.Cls``), the run of the other
        spec is refused, never taken for this one's."""
        path = self.path(unit)
        if not path.exists():
            return None
        stored = self._read(path)
        if stored.method != unit.method:
            raise StoreError(
                f"{path}: holds a run of method spec {stored.method!r}, not {unit.method!r} "
                "(the two share a folder name); use another --store"
            )
        return stored

    def put(
        self, unit: Unit, run: dict[str, Any], method_name: str, bco: dict[str, Any], provenance: dict[str, Any]
    ) -> Path:
        """Store one run (atomically; replaces an earlier copy of the same key)."""
        path = self.path(unit)
        atomic_write_json(
            path,
            {
                "format": FORMAT,
                "key": {
                    "method": unit.method,
                    "task": unit.task,
                    "seed": unit.seed,
                    "settings": unit.settings,
                    "settings_hash": unit.settings_hash,
                },
                "method_name": method_name,
                "run": run,
                "bco": bco,
                "provenance": provenance,
                "stored": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            },
        )
        return path

    def runs(
        self, method: str | None = None, settings: dict[str, Any] | None = None, task: str | None = None
    ) -> Iterator[StoredRun]:
        """Every stored run, or those of one method spec / settings / task (read from their
        folders only). Temp files of writes in progress start with '.' and are skipped."""
        base = self.root / "runs"
        if not base.is_dir():
            return
        pattern = "/".join(
            (
                method_slug(method) if method else "*",
                task or "*",
                settings_hash(settings) if settings is not None else "*",
                "seed-*.json",
            )
        )
        for path in sorted(base.glob(pattern), key=lambda p: (p.parent, int(p.stem.split("-")[1]))):
            yield self._read(path)

    def todo(self, units: list[Unit], current_hashes: dict[str, str]) -> tuple[list[Unit], list[StoredRun]]:
        """The units without a finished, current run here; and the stale runs among the rest."""
        todo, stale = [], []
        for unit in units:
            stored = self.get(unit)
            if stored is not None and stored.done(current_hashes):
                continue
            if stored is not None and stored.stale(current_hashes):
                stale.append(stored)
            todo.append(unit)
        return todo, stale

    def _read(self, path: Path) -> StoredRun:
        try:
            record = read_json(path)
            if record.get("format") != FORMAT:
                raise ValueError(f"format is not {FORMAT}")
            key = record["key"]
            stored = StoredRun(
                path,
                key["method"],
                record["method_name"],
                key["task"],
                int(key["seed"]),
                key["settings"],
                record["run"],
                record["bco"],
                record["provenance"],
            )
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as e:
            raise StoreError(f"{path}: not a readable stored run ({e})") from None
        if settings_hash(stored.settings) != key.get("settings_hash") or path != self.path(stored.unit()):
            raise StoreError(f"{path}: its key does not match where it is stored (moved by hand?)")
        return stored


def _results_runs(paths: list[Path]) -> Iterator[tuple[Unit, dict[str, Any], dict[str, Any]]]:
    """(unit, run, results file) for every run of results files, keyed as a sweep keys it."""
    from xdio_bench.evaluation.results import load_results
    from xdio_bench.tasks import get_task

    for path in paths:
        results = load_results(path)
        settings = results["config"].get("settings")
        if not isinstance(settings, dict):
            raise StoreError(f"{path}: no config.settings (not written by eval or sweep)")
        for run in results["runs"]:
            yield make_unit(results["method_spec"], get_task(run["task"]).key, run["seed"], settings), run, results


def import_results(paths: list[Path], store: RunStore, overwrite: bool = False) -> tuple[int, int]:
    """Put the runs of results files (e.g. the shipped leaderboard entries) into ``store``, each
    with its file's BCO config and provenance; return (stored, already there)."""
    added = kept = 0
    for unit, run, results in _results_runs(paths):
        if not overwrite and store.path(unit).exists():
            kept += 1
            continue
        store.put(unit, run, results["method"], results["config"]["bco"].get(run["task"], {}), results["provenance"])
        added += 1
    return added, kept


def prune_held(paths: list[Path], store: RunStore, dry_run: bool = False) -> tuple[list[Path], list[Path]]:
    """Remove from ``store`` the runs that results files hold (a landed entry's runs, once it is
    on the board); return (removed, kept apart). A stored run is removed only if it is the file's
    run field for field; one of the same key that differs (a rerun on another host) is kept and
    returned, for its owner to look at. Every file is read before anything is removed, so a file
    that cannot be read removes nothing."""
    held = list(_results_runs(paths))
    removed: list[Path] = []
    differ: list[Path] = []
    for unit, run, _ in held:
        stored = store.get(unit)
        if stored is None:
            continue
        if stored.path not in removed and stored.path not in differ:  # two files may hold one key
            (removed if stored.run == run else differ).append(stored.path)
    if not dry_run:
        for path in removed:
            path.unlink()
            for folder in (path.parent, path.parent.parent, path.parent.parent.parent):
                if not any(folder.iterdir()):
                    folder.rmdir()
    return removed, differ
