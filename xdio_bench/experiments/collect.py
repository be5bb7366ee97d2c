"""Results files built from a run store (what ``merge`` and the part files did by hand).

With units (a suite's or a sweep's grid), each entry name gets exactly its units' stored runs;
without, every (method spec, settings) in the store becomes one file named
``<method><suffix>.json``. Runs built from since-rebuilt data are stale: listed and left out.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from xdio_bench._io import atomic_write_json
from xdio_bench.experiments.store import RunStore, StoredRun
from xdio_bench.experiments.suites import Unit, entry_suffix, method_slug


class CollectError(ValueError):
    """Runs that cannot share one results file (another method, settings or BCO config)."""


@dataclass
class CollectReport:
    written: dict[str, Path] = field(default_factory=dict)  # entry name -> file
    stale: list[StoredRun] = field(default_factory=list)
    missing: dict[str, int] = field(default_factory=dict)  # entry name -> units not in the store


def build_results(name: str, runs: list[StoredRun]) -> dict[str, Any]:
    """One results file (``xdio-bench-results-v1``) from stored runs of one method and settings.

    The file's provenance is this process's (the collector's); each run's own provenance is kept
    under ``run_provenance`` (grouped: which (task, seed) ran under which)."""
    from xdio_bench.evaluation.results import grouped_provenance, new_results, summarise_runs
    from xdio_bench.tasks import get_task

    first = runs[0]
    results = new_results(first.method_name, first.method, {"settings": first.settings, "bco": {}})
    by_run: dict[tuple[str, int], dict[str, Any]] = {}
    for r in runs:
        if (r.method, r.method_name, r.settings) != (first.method, first.method_name, first.settings):
            raise CollectError(
                f"entry {name}: {r.path} is of {r.method} {r.settings}, not {first.method} {first.settings}"
            )
        task_id = get_task(r.task).env_id
        if results["config"]["bco"].setdefault(task_id, r.bco) != r.bco:
            raise CollectError(
                f"entry {name}: {r.path} ran another BCO config on {r.task} than "
                "other runs of it (rerun them, or collect into another folder)"
            )
        by_run[(task_id, r.seed)] = r.provenance
    results["runs"] = sorted((r.run for r in runs), key=lambda run: (run["task"], run["seed"]))
    results["dataset_hashes"] = {k: v for run in results["runs"] for k, v in run.get("dataset_hashes", {}).items()}
    results["summary"] = summarise_runs(results["runs"])
    results["run_provenance"] = grouped_provenance(by_run)
    results["updated"] = results["created"]
    return results


def group_runs(
    store: RunStore, units: list[Unit] | None, any_task: bool = False
) -> tuple[dict[str, list[StoredRun]], dict[str, int]]:
    """Entry name -> its stored runs; and entry name -> how many of its units are not stored.

    An entry is (method spec, settings, the tasks of its units): it holds every stored run of
    those, whatever the seed (``any_task``: on any task, as an ad-hoc sweep's file accumulates
    the tasks of every sweep into it). Without units, each (method, settings) is an entry."""
    groups: dict[str, list[StoredRun]] = {}
    missing: dict[str, int] = {}
    if units is None:
        for stored in store.runs():
            name = method_slug(stored.method) + entry_suffix(stored.settings)
            groups.setdefault(name, []).append(stored)
        owners: dict[str, tuple] = {}
        for name, runs in groups.items():
            for r in runs:
                owner = (r.method, json.dumps(r.settings, sort_keys=True))
                if owners.setdefault(name, owner) != owner:
                    raise CollectError(
                        f"entry {name}: runs of {owners[name][0]} {owners[name][1]} and of "
                        f"{owner[0]} {owner[1]} share a name; collect with --suite"
                    )
        return groups, missing
    specs: dict[str, tuple[str, str, set[str]]] = {}
    for unit in units:
        method, settings, tasks = specs.setdefault(unit.entry, (unit.method, unit.settings_json, set()))
        if (method, settings) != (unit.method, unit.settings_json):
            raise CollectError(
                f"entry {unit.entry}: both {method} {settings} and {unit.method} "
                f"{unit.settings_json}; give the suite's groups distinct entry names"
            )
        tasks.add(unit.task)
        if not store.path(unit).exists():
            missing[unit.entry] = missing.get(unit.entry, 0) + 1
    for name, (method, settings, tasks) in specs.items():
        for task in [None] if any_task else sorted(tasks):
            groups.setdefault(name, []).extend(store.runs(method, json.loads(settings), task))
        if not groups[name]:
            del groups[name]
    return groups, missing


def collect(
    store: RunStore,
    out_dir: Path,
    units: list[Unit] | None = None,
    current_hashes: dict[str, str] | None = None,
    any_task: bool = False,
) -> CollectReport:
    """Write one results file per entry into ``out_dir`` from ``store`` (stale runs left out);
    entries as :func:`group_runs` makes them."""
    from xdio_bench.data.store import installed_hashes
    from xdio_bench.tasks import get_task

    current = installed_hashes() if current_hashes is None else current_hashes
    groups, missing = group_runs(store, units, any_task)
    report = CollectReport(missing=missing)
    for name, runs in sorted(groups.items()):
        fresh = [r for r in runs if not r.stale(current)]
        report.stale += [r for r in runs if r.stale(current)]
        if not fresh:
            continue
        path = Path(out_dir) / f"{name}.json"
        built = build_results(name, fresh)
        if path.exists():
            _check_replaceable(path, built, {(get_task(r.task).env_id, r.seed) for r in runs})
        atomic_write_json(path, built)
        report.written[name] = path
    return report


def _check_replaceable(path: Path, built: dict[str, Any], stored: set[tuple[str, int]]) -> None:
    """A results file is rewritten from the store only if it holds the same method, settings
    and BCO configurations and no run the store lacks (``stored``: the entry's stored (task id,
    seed), stale ones included, which are left out on purpose): otherwise the rewrite would lose
    runs (an ``eval`` into ``results/`` beside a sweep's entry of the same name, say)."""
    from xdio_bench.evaluation.results import ResultsError, load_results, normalise, setting_of

    try:
        old = load_results(path)
    except ResultsError as e:
        raise CollectError(f"{path}: exists and is not a results file to rebuild ({e}); move it") from None
    same = setting_of(old) == setting_of(built) and all(
        normalise(old.get("config", {}).get("bco", {}).get(t, bco)) == normalise(bco)
        for t, bco in built["config"]["bco"].items()
    )
    if not same:
        raise CollectError(
            f"{path}: holds results of another method or configuration than the store's "
            f"entry {built['method']} {built['config']['settings']}; collect into another "
            "--out-dir, or move the file"
        )
    lost = sorted((r["task"], r["seed"]) for r in old["runs"] if (r["task"], r["seed"]) not in stored)
    if lost:
        task, seed = lost[0]
        raise CollectError(
            f"{path}: holds {len(lost)} run(s) the store lacks ({task} seed {seed}, …); "
            f"`xdio-bench store-import {path}` them into the store first"
        )
