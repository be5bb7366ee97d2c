"""Re-run verification: do sampled runs of an entry come out the same on this machine?

``xdio-bench verify ENTRY --rerun K`` draws K finished (task, seed) runs with a seeded generator,
re-runs each from the entry's ``method_spec`` with the entry's settings and BCO configuration, and
compares every per-episode return. On one platform (same CPU kind, torch, MuJoCo, numpy) a run is
deterministic: every network and stream is seeded and torch runs single-threaded, so the returns
agree bit for bit (measured: max |Δ| = 0 on the shipped moment-matching and identity entries).
The tolerance is therefore tight, :data:`RETURN_TOLERANCE` relative to the return scale: loose
enough for last-bit differences of a float reduction order, far below any change of a policy
(one episode step of a different action moves a return by ~1e-3 or more).

"One platform" includes the CPU's vector unit, by which torch picks its float kernels: a run made
on an AVX-512 host reruns slightly apart on an AVX2 one (docs/specification.md §6). Each outcome
carries the capability the run was recorded under, where its file says (``run_provenance``), so
a difference can be told from a change of host.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from xdio_bench.leaderboard.validate import Entry

RETURN_TOLERANCE = 1e-6


@dataclass
class RerunOutcome:
    task: str
    seed: int
    max_abs_diff: float      # over every episode of every inference task
    recorded_score: float
    rerun_score: float | None
    seconds: float
    error: str | None = None
    recorded_cpu: str | None = None  # the recording host's torch CPU capability, if its file says

    @property
    def ok(self) -> bool:
        return self.error is None and self.max_abs_diff <= RETURN_TOLERANCE * max(1.0, abs(self.recorded_score))


def sample_runs(entry: Entry, k: int, seed: int = 0, task: str | None = None) -> list[tuple[str, int]]:
    """K distinct finished (task, seed) runs of ``entry``, drawn with ``seed`` (printed, so anyone
    can redraw the same sample)."""
    from xdio_bench.tasks import get_task

    wanted = None if task is None else get_task(task).env_id  # M-A2A is v0, M-A2A-v1 v1
    runs = sorted((r["task"], r["seed"]) for r in entry.results["runs"] if r["status"] == "ok"
                  and (wanted is None or r["task"] == wanted))
    if not runs:
        raise ValueError(f"entry {entry.name!r} has no finished run" + (f" on {task}" if task else ""))
    k = min(k, len(runs))
    picks = np.random.default_rng(seed).choice(len(runs), size=k, replace=False)
    return [runs[i] for i in sorted(picks)]


def run_again(entry: Entry, task: str, seed: int):
    """One (task, seed) run of ``entry`` computed afresh, with the entry's method, settings and BCO
    configuration (a ``protocol.RunResult``)."""
    from xdio_bench.evaluation.anonymity import settings_protocol
    from xdio_bench.evaluation.bco import BCOConfig
    from xdio_bench.evaluation.protocol import run
    from xdio_bench.methods import resolve_method

    settings = entry.settings
    bco = {k: tuple(v) if isinstance(v, list) else v for k, v in entry.results["config"]["bco"][task].items()}
    return run(resolve_method(entry.results["method_spec"]), task, seed, num_proxy=settings.get("num_proxy"),
               num_demos=settings.get("num_demos"), config=BCOConfig(**bco),
               protocol=settings_protocol(settings))


def rerun(entry: Entry, picks: list[tuple[str, int]],
          on_done: Callable[[RerunOutcome], None] | None = None) -> list[RerunOutcome]:
    """Re-run each (task, seed) of ``picks`` and compare its returns with the entry's."""
    from xdio_bench.evaluation.results import provenance_by_run

    recorded = {(r["task"], r["seed"]): r for r in entry.results["runs"]}
    recorded_cpu = {k: p.get("cpu_capability") for k, p in provenance_by_run(entry.results, entry.name).items()}
    outcomes = []
    for task, seed in picks:
        start = time.perf_counter()
        result = run_again(entry, task, seed)
        old, cpu = recorded[(task, seed)], recorded_cpu.get((task, seed))
        if result.status != "ok":
            outcome = RerunOutcome(task, seed, float("inf"), old["score"], None, time.perf_counter() - start,
                                   f"rerun {result.status}: {result.error}", cpu)
        else:
            diffs = [np.max(np.abs(np.asarray(result.inference[s]["returns"]) - np.asarray(old["inference"][s]["returns"])))
                     for s in old["inference"]]
            outcome = RerunOutcome(task, seed, float(max(diffs)), old["score"], result.score,
                                   time.perf_counter() - start, recorded_cpu=cpu)
        outcomes.append(outcome)
        if on_done:
            on_done(outcome)
    return outcomes
