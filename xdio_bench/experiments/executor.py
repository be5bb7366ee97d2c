"""Run the units a store lacks: in this process (the default; Ray is not imported), or as one
Ray task per run (``workers`` starts a local Ray with that many CPUs; ``address`` joins a cluster).

The driver writes each run into the store as it comes back (``ray.wait``), so workers need no
shared file system, only the package and its data; a killed driver loses the runs in flight,
never a finished one, and its restart skips what the store holds. A worker killed mid-run (OOM,
``kill -9``, a lost node) is retried by Ray (``max_retries``).
"""

from __future__ import annotations

import functools
import itertools
import json
import os
import sys
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import Any

from xdio_bench.experiments.store import RunStore, StoredRun
from xdio_bench.experiments.suites import Unit

# One thread per run: the protocol's networks are small, and N runs on N cores must not fight
# over them (xdio_bench.seeding sets torch's own count; these reach BLAS before torch loads).
THREAD_VARS = {
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "NUMEXPR_NUM_THREADS": "1",
    "VECLIB_MAXIMUM_THREADS": "1",
}
# Forwarded from the driver's environment to Ray workers when set.
FORWARDED_VARS = ("XDIO_BENCH_DATA", "MUJOCO_GL")
MAX_RETRIES = 3


class ExecutorError(ValueError):
    """The executor asked for cannot run here (Ray not installed)."""


@dataclass
class SweepReport:
    """What a sweep did: units asked for, run, skipped (stored), stale reruns, harness errors."""

    total: int
    ran: int = 0
    skipped: int = 0
    stale: list[StoredRun] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)


def unit_payload(unit: Unit, inverse_store: str | os.PathLike | None = None) -> dict[str, Any]:
    """What a worker needs to run a unit (plain JSON-able data); ``inverse_store``: the folder
    its inverse model is loaded from and stored into (shared with the other runs)."""
    payload = {"method": unit.method, "task": unit.task, "seed": unit.seed, "settings": unit.settings}
    if inverse_store is not None:
        payload["inverse_store"] = os.fspath(inverse_store)
    return payload


def bco_config(task: Any, settings: dict[str, Any]) -> Any:
    """The BCO configuration of a run: the agent family's defaults, BCO(α), the overrides."""
    from xdio_bench.evaluation.bco import task_config

    overrides = {k: tuple(v) if isinstance(v, list) else v for k, v in settings.get("overrides", {}).items()}
    return task_config(task, **{"alpha_iterations": settings.get("alpha_iterations", 0), **overrides})


@functools.lru_cache(maxsize=1)
def _provenance() -> dict[str, Any]:
    from xdio_bench.evaluation.results import provenance

    return provenance()


def execute(payload: dict[str, Any]) -> dict[str, Any]:
    """Run one unit from fit to score (in this process or a Ray worker); return the results
    file's per-run dict, the method's name, the BCO config and this process's provenance."""
    for k, v in THREAD_VARS.items():
        os.environ.setdefault(k, v)
    from xdio_bench.evaluation.anonymity import settings_protocol
    from xdio_bench.evaluation.protocol import run, use_inverse_store
    from xdio_bench.methods import resolve_method
    from xdio_bench.tasks import get_task

    provenance = _provenance()  # before the run: the code as it was when the run started
    use_inverse_store(payload.get("inverse_store"))
    method = resolve_method(payload["method"])
    task = get_task(payload["task"])
    settings = payload["settings"]
    config = bco_config(task, settings)
    result = run(
        method,
        task,
        payload["seed"],
        num_proxy=settings.get("num_proxy"),
        num_demos=settings.get("num_demos"),
        config=config,
        protocol=settings_protocol(settings),
    )
    return {"run": asdict(result), "method_name": method.name, "bco": config.to_dict(), "provenance": provenance}


def _order(units: list[Unit], interleave: bool = False) -> list[Unit]:
    """Runs that share an inverse model (agent domain, seed, BCO config) side by side, so a
    process's cache (xdio_bench.evaluation.protocol) trains it once for all of them.

    ``interleave`` (Ray): the first run of every such group, then the second of every group, and
    so on. Workers take runs in about this order, so the runs in flight at once need distinct
    inverse models, and by the time a group's second run starts its first has usually stored
    the model (STORE/inverse) for it to load, rather than two workers fitting the same one."""
    from xdio_bench.tasks import get_task

    def group(u: Unit) -> tuple:
        return (get_task(u.task).agent, u.seed, json.dumps(u.settings.get("overrides"), sort_keys=True))

    ordered = sorted(units, key=lambda u: (*group(u), u.method, u.task))
    if not interleave:
        return ordered
    groups: dict[tuple, list[Unit]] = {}
    for u in ordered:
        groups.setdefault(group(u), []).append(u)
    rounds = itertools.zip_longest(*groups.values())
    return [u for round_ in rounds for u in round_ if u is not None]


Callback = Callable[[Unit, "dict[str, Any] | None", "str | None"], None]


def run_units(
    units: list[Unit],
    store: RunStore,
    *,
    workers: int | None = None,
    address: str | None = None,
    current_hashes: dict[str, str] | None = None,
    on_start: Callable[[int], None] | None = None,
    on_done: Callback | None = None,
    max_retries: int = MAX_RETRIES,
) -> SweepReport:
    """Run every unit that ``store`` lacks (or holds stale or failed) and store each result.

    ``workers=None`` and ``address=None``: in this process, one after another. Otherwise Ray:
    ``address`` joins a running cluster ("auto", "HOST:PORT"), else a local Ray with ``workers``
    CPUs is started and shut down. ``on_start(n)`` is told how many will run; ``on_done(unit,
    outcome, error)`` after each."""
    from xdio_bench.data.store import installed_hashes

    current = installed_hashes() if current_hashes is None else current_hashes
    todo, stale = store.todo(units, current)
    report = SweepReport(total=len(units), skipped=len(units) - len(todo), stale=stale)
    todo = _order(todo, interleave=workers is not None or address is not None)
    inverse_root = store.inverse_root
    if on_start:
        on_start(len(todo))
    if not todo:
        return report

    def finish(unit: Unit, outcome: dict[str, Any] | None, error: str | None) -> None:
        if outcome is not None:
            store.put(unit, outcome["run"], outcome["method_name"], outcome["bco"], outcome["provenance"])
            report.ran += 1
        else:
            report.errors.append(f"{unit.method} {unit.task} seed {unit.seed}: {error}")
        if on_done:
            on_done(unit, outcome, error)

    if workers is None and address is None:
        for unit in todo:
            finish(unit, execute(unit_payload(unit, inverse_root)), None)
        return report
    _run_on_ray(todo, finish, workers, address, max_retries, inverse_root)
    return report


def ray_runtime_env(local: bool) -> dict[str, Any]:
    """Environment of the Ray workers: one thread each, the data root, and (local Ray only) the
    driver's import path, so a method in the user's own folder imports in the workers too."""
    env = dict(THREAD_VARS)
    env.update({k: os.environ[k] for k in FORWARDED_VARS if k in os.environ})
    if local:
        paths = [os.getcwd(), *(p for p in sys.path if p and os.path.isdir(p))]
        env["PYTHONPATH"] = os.pathsep.join(dict.fromkeys(paths))
    return {"env_vars": env}


def _run_on_ray(
    todo: list[Unit],
    finish: Callable[[Unit, Any, Any], None],
    workers: int | None,
    address: str | None,
    max_retries: int,
    inverse_root: os.PathLike | None = None,
) -> None:
    import logging

    try:
        import ray
        from ray.exceptions import RayError
    except ImportError:
        raise ExecutorError("--workers and --address run on Ray: pip install 'xdio-bench[ray]'") from None

    started = False
    if not ray.is_initialized():
        if address is not None:
            try:
                ray.init(
                    address=address,
                    runtime_env=ray_runtime_env(local=False),
                    logging_level=logging.WARNING,
                    log_to_driver=False,
                )
            except (ConnectionError, ValueError, RuntimeError) as e:
                raise ExecutorError(f"--address {address}: no Ray cluster there ({' '.join(str(e).split())})") from None
        else:
            # address="local": a new Ray of our own, even where `ray start` left a cluster running
            ray.init(
                address="local",
                num_cpus=workers,
                include_dashboard=False,
                runtime_env=ray_runtime_env(local=True),
                logging_level=logging.WARNING,
                log_to_driver=False,
            )
        started = True
    try:
        remote = ray.remote(num_cpus=1, max_retries=max_retries, retry_exceptions=False)(execute)
        pending = {remote.remote(unit_payload(u, inverse_root)): u for u in todo}
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                unit = pending.pop(ref)
                try:
                    outcome = ray.get(ref)
                except RayError as e:  # the harness raised, or the worker died max_retries + 1 times
                    cause = getattr(e, "cause", None)
                    finish(unit, None, f"{type(cause or e).__name__}: {' '.join(str(cause or e).split())[:300]}")
                    continue
                finish(unit, outcome, None)
    finally:
        if started:
            ray.shutdown()
