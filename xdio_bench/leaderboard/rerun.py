"""Re-run verification: do sampled runs of an entry come out the same on this machine?

``xdio-bench verify ENTRY --rerun K`` draws K finished (task, seed) runs with a seeded generator,
re-runs each from the entry's ``method_spec`` with the entry's settings and BCO configuration, and
compares every per-episode return. Each rerun gets one of three verdicts:

* **reproduces bit for bit**: every return within :data:`RETURN_TOLERANCE` (relative to the return
  scale: last-bit differences of a reduction order, far below any change of a policy). On one
  host kind (same CPU capability, vendor and model, BLAS kernels, torch, numpy, MuJoCo) a run is deterministic: every
  network and stream is seeded and torch runs single-threaded.
* **consistent within noise (another host kind)**: not bit for bit, but the run was recorded on a
  host of another kind (or one that did not record its kind: runs made before the CPU's vendor
  was recorded count as such, since MKL computes differently on two CPUs of one capability),
  whose float kernels differ in the
  last bits; BCO amplifies those into another policy, so the rerun is another draw of the same
  method. It is judged against the entry's own seed-to-seed spread: per inference split,
  z = |rerun score − recorded score| / (√2 σ), σ the standard deviation of that split's score over
  the entry's seeds of the task (√2: the difference of two draws, an upper bound when the two
  share the seed's data). Two tests, each at half of :data:`FAMILY_ALPHA`: every z stays below
  the two-sided normal quantile, Bonferroni-corrected over every split of every rerun of the
  call, and together the reruns' Σ z² stays below the χ² quantile with one degree of freedom a
  split (the joint test: runs of other code that each sit within the spread give themselves away
  over several reruns). A correct entry fails a call at most 1 % of the time; runs made by other
  code are caught where they differ from what the entry's method gives by more than that spread
  allows, and only a host of the run's own kind can tell apart code whose scores are closer.
* **differs**: anything else, including any difference on a host of the run's own kind, a failed
  rerun, and a task with fewer than :data:`MIN_SPREAD_SEEDS` seeds or no spread to judge by.

Measured in docs/specification.md §6 (verify across capabilities).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from xdio_bench.leaderboard.validate import Entry

RETURN_TOLERANCE = 1e-6
FAMILY_ALPHA = 0.01
MIN_SPREAD_SEEDS = 3
SAME, NOISE, DIFFERS = "reproduces bit for bit", "consistent within noise (another host kind)", "differs"
# what must agree for a run to reproduce bit for bit (seeding.host)
HOST_KIND = ("cpu_capability", "cpu_vendor", "cpu_model", "blas", "machine", "torch", "numpy", "mujoco")


@dataclass
class RerunOutcome:
    task: str
    seed: int
    max_abs_diff: float  # over every episode of every inference task
    recorded_score: float
    rerun_score: float | None
    seconds: float
    error: str | None = None
    recorded_host: dict[str, Any] | None = None  # where the run was made, where its file says
    rerun_host: dict[str, Any] | None = None
    split_z: dict[str, float] = field(default_factory=dict)  # per split: |Δ score| / (√2 σ)
    verdict: str = DIFFERS
    why: str = ""

    @property
    def bit_for_bit(self) -> bool:
        return self.error is None and self.max_abs_diff <= RETURN_TOLERANCE * max(1.0, abs(self.recorded_score))

    @property
    def ok(self) -> bool:
        return self.verdict != DIFFERS


def same_kind(a: dict[str, Any] | None, b: dict[str, Any] | None) -> bool | None:
    """Whether two hosts are of one kind (None: the recording host did not say). A record
    without the CPU's vendor says too little: hosts of one torch capability and other vendors
    compute differently (MKL's dispatch; docs/specification.md §6), so such a run is judged
    against the spread, never called a difference on a host "of its own kind"."""
    if not a or not b or not a.get("cpu_capability") or not a.get("cpu_vendor"):
        return None
    keys = [k for k in HOST_KIND if k in a and k in b]  # older provenance records lack blas, machine
    return all(a[k] == b[k] for k in keys)


def kind_difference(recorded: dict[str, Any] | None, rerun: dict[str, Any] | None) -> str:
    """Why two hosts are not known to be of one kind, in a few words."""
    if not recorded or not recorded.get("cpu_capability"):
        return "the run's host is not recorded"
    differ = [
        f"{k} {recorded[k]} → {(rerun or {}).get(k)}"
        for k in HOST_KIND
        if k in recorded and recorded[k] != (rerun or {}).get(k)
    ]
    if differ:
        return "another host: " + ", ".join(differ)
    return "the run's host did not record its CPU vendor"


def z_threshold(n_comparisons: int, alpha: float = FAMILY_ALPHA / 2) -> float:
    """The two-sided normal quantile at ``alpha`` over ``n_comparisons`` (Bonferroni)."""
    from scipy.stats import norm

    return float(norm.ppf(1 - alpha / (2 * max(1, n_comparisons))))


def chi2_threshold(n_splits: int, alpha: float = FAMILY_ALPHA / 2) -> float:
    """The bound on Σ z² over ``n_splits`` split comparisons (z standard normal under the null)."""
    from scipy.stats import chi2

    return float(chi2.ppf(1 - alpha, max(1, n_splits)))


def split_spread(entry: Entry, task: str) -> dict[str, float]:
    """Per inference split: the standard deviation (ddof 1) of its score over the entry's
    finished seeds of ``task`` (nan with fewer than MIN_SPREAD_SEEDS seeds)."""
    runs = [r for r in entry.results["runs"] if r["task"] == task and r["status"] == "ok"]
    splits = list(runs[0]["inference"]) if runs else []
    return {
        s: float(np.std([r["inference"][s]["score"] for r in runs], ddof=1))
        if len(runs) >= MIN_SPREAD_SEEDS
        else math.nan
        for s in splits
    }


def judge(outcomes: list[RerunOutcome]) -> list[RerunOutcome]:
    """Give every outcome its verdict (module docstring), in place; returns them."""
    n = sum(max(1, len(o.split_z)) for o in outcomes)
    limit = z_threshold(n)
    for o in outcomes:
        kind = same_kind(o.recorded_host, o.rerun_host)
        if o.error is not None:
            o.verdict, o.why = DIFFERS, o.error
        elif o.bit_for_bit:
            o.verdict, o.why = SAME, ""
        elif kind:
            o.verdict, o.why = DIFFERS, "a host of the run's own kind reproduces it bit for bit"
        elif not o.split_z or any(math.isnan(z) for z in o.split_z.values()):
            o.verdict, o.why = (
                DIFFERS,
                (
                    f"no seed-to-seed spread to judge by (fewer than {MIN_SPREAD_SEEDS} "
                    "seeds, or every seed scores alike)"
                ),
            )
        else:
            worst = max(o.split_z, key=lambda s: o.split_z[s])
            if o.split_z[worst] <= limit:
                o.verdict = NOISE
                o.why = (
                    f"{kind_difference(o.recorded_host, o.rerun_host)}; max z {o.split_z[worst]:.2f} ≤ "
                    f"{limit:.2f} (the entry's seed-to-seed spread)"
                )
            else:
                o.verdict = DIFFERS
                o.why = f"{worst}: z {o.split_z[worst]:.1f} > {limit:.2f} (the entry's seed-to-seed spread)"
    judged = [o for o in outcomes if o.verdict == NOISE]
    n_splits = sum(len(o.split_z) for o in judged)
    total = sum(z * z for o in judged for z in o.split_z.values())
    if judged and total > chi2_threshold(n_splits):
        for o in judged:
            o.verdict = DIFFERS
            o.why = (
                f"each within the spread, but together the {len(judged)} rerun(s) differ: Σ z² {total:.1f} > "
                f"{chi2_threshold(n_splits):.1f} over {n_splits} splits"
            )
    return outcomes


def sample_runs(entry: Entry, k: int, seed: int = 0, task: str | None = None) -> list[tuple[str, int]]:
    """K distinct finished (task, seed) runs of ``entry``, drawn with ``seed`` (printed, so anyone
    can redraw the same sample)."""
    from xdio_bench.tasks import get_task

    wanted = None if task is None else get_task(task).env_id  # M-A2A is v0, M-A2A-v1 v1
    runs = sorted(
        (r["task"], r["seed"])
        for r in entry.results["runs"]
        if r["status"] == "ok" and (wanted is None or r["task"] == wanted)
    )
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
    bco: dict[str, Any] = {
        k: tuple(v) if isinstance(v, list) else v for k, v in entry.results["config"]["bco"][task].items()
    }
    return run(
        resolve_method(entry.results["method_spec"]),
        task,
        seed,
        num_proxy=settings.get("num_proxy"),
        num_demos=settings.get("num_demos"),
        config=BCOConfig(**bco),
        protocol=settings_protocol(settings),
    )


def recorded_hosts(entry: Entry) -> dict[tuple[str, int], dict[str, Any]]:
    """(task, seed) -> the host its run was made on: the run's own record, else its group in
    ``run_provenance``, else the file's provenance when the file has no groups (one process
    wrote it). Runs with none of these are left out: their host is not known."""
    from xdio_bench.evaluation.results import provenance_by_run

    results = entry.results
    grouped = provenance_by_run(results, entry.name)
    out: dict[tuple[str, int], dict[str, Any]] = {}
    for r in results["runs"]:
        key = (r["task"], r["seed"])
        where = r.get("host") or grouped.get(key) or (None if results.get("run_provenance") else results["provenance"])
        if where and where.get("cpu_capability"):
            out[key] = where
    return out


def rerun(
    entry: Entry, picks: list[tuple[str, int]], on_done: Callable[[RerunOutcome], None] | None = None
) -> list[RerunOutcome]:
    """Re-run each (task, seed) of ``picks``, compare its returns with the entry's, and judge
    every outcome (``judge``); ``on_done`` sees each outcome as it comes, before the verdicts."""
    recorded = {(r["task"], r["seed"]): r for r in entry.results["runs"]}
    hosts = recorded_hosts(entry)
    outcomes = []
    for task, seed in picks:
        start = time.perf_counter()
        result = run_again(entry, task, seed)
        old = recorded[(task, seed)]
        if result.status != "ok":
            outcome = RerunOutcome(
                task,
                seed,
                float("inf"),
                old["score"],
                None,
                time.perf_counter() - start,
                f"rerun {result.status}: {result.error}",
                hosts.get((task, seed)),
                result.host,
            )
        else:
            diffs = [
                np.max(np.abs(np.asarray(result.inference[s]["returns"]) - np.asarray(old["inference"][s]["returns"])))
                for s in old["inference"]
            ]
            spread = split_spread(entry, task)
            z = {
                s: abs(result.inference[s]["score"] - old["inference"][s]["score"]) / (math.sqrt(2) * spread[s])
                if spread[s] > 0
                else math.nan
                for s in old["inference"]
            }
            outcome = RerunOutcome(
                task,
                seed,
                float(max(diffs)),
                old["score"],
                result.score,
                time.perf_counter() - start,
                None,
                hosts.get((task, seed)),
                result.host,
                z,
            )
        outcomes.append(outcome)
        if on_done:
            on_done(outcome)
    return judge(outcomes)
