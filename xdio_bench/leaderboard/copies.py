"""One entry, one set of runs: which entries of a board hold the same runs.

Two finished runs of one (task, seed) are *the same run* when the per-episode returns of one
are, episode for episode, an affine function of the other's (a copy, or a copy whose every
return was shifted, scaled or jittered by a tiny amount): after the least-squares fit
``y ≈ a·x + b`` the residual's root mean square is at most :data:`COPY_TOLERANCE` of the spread
of ``y``. Measured on the shipped board, two runs of *different* methods on the same (task, seed)
never come closer than 1.25e-3 (cca and ground-truth on V-R2R), twelve times the tolerance; the
same method in two protocols can be exactly equal (a permutation-equivariant map such as CCA's).

Not every run can be told apart from another: on the letter tasks an episode's return counts
the letter's points reached, so many different policies score the same few integers. A run is a
fingerprint only when its returns take at least :data:`MIN_DISTINCT` distinct values and at least
:data:`MIN_DISTINCT_FRACTION` of its episodes; other runs are never called copies.

Pairs that are not compared: the same ``method_spec`` in another setting (another protocol,
another K: the same method may give the same runs there), and the methods whose maps are one map
by construction on a task (:data:`EQUAL_BY_CONSTRUCTION`).
"""

from __future__ import annotations

import json
from collections.abc import Mapping

import numpy as np

from xdio_bench.leaderboard.validate import Entry

COPY_TOLERANCE = 1e-4
MIN_DISTINCT, MIN_DISTINCT_FRACTION = 8, 0.2
# (method, method) -> tasks where their maps are the same map: on D-R2R the agent's body is the
# expert's (only its dynamics differ), so the exact map, ground-truth's, is the identity.
EQUAL_BY_CONSTRUCTION: dict[frozenset[str], tuple[str, ...]] = {
    frozenset({"identity", "ground-truth"}): ("xDIO/D-R2R-v0",),
}


def fingerprint(run: dict) -> np.ndarray | None:
    """A finished run's per-episode returns, splits in sorted order; None where they cannot tell
    the run apart (not finished, or too few distinct values)."""
    if run.get("status") != "ok" or not run.get("inference"):
        return None
    returns = np.concatenate(
        [np.asarray(run["inference"][s]["returns"], dtype=float) for s in sorted(run["inference"])]
    )
    distinct = len(np.unique(returns))
    return returns if distinct >= max(MIN_DISTINCT, MIN_DISTINCT_FRACTION * len(returns)) else None


def same_run(x: np.ndarray, y: np.ndarray) -> bool:
    """Whether ``y`` is, return for return, an affine function of ``x`` up to COPY_TOLERANCE."""
    if x.shape != y.shape:
        return False
    design = np.stack([x, np.ones_like(x)], axis=1)
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    residual = float(np.sqrt(np.mean((design @ coef - y) ** 2)))
    return residual <= COPY_TOLERANCE * float(np.std(y))


def setting_key(entry: Entry) -> str:
    """What an entry's runs were made under, as one string: its protocol and its setting (the
    protocol's default, or the variation)."""
    s = entry.settings
    variation = (
        "default"
        if entry.default_setting
        else json.dumps(
            [s.get("num_demos"), s.get("num_proxy"), s.get("alpha_iterations"), s.get("overrides")], sort_keys=True
        )
    )
    return f"{entry.protocol} {variation}"


def compared(a: Entry, b: Entry, task: str) -> bool:
    """Whether runs of ``a`` and ``b`` on ``task`` may not be the same run (module docstring)."""
    if a.results["method_spec"] == b.results["method_spec"] and setting_key(a) != setting_key(b):
        return False
    return task not in EQUAL_BY_CONSTRUCTION.get(frozenset({a.method, b.method}), ())


def shared_runs(a: Entry, b: Entry) -> list[tuple[str, int]]:
    """The (task, seed) runs that ``a`` and ``b`` both hold as the same run, sorted."""
    theirs = {(r["task"], r["seed"]): r for r in b.results["runs"]}
    found = []
    for run in a.results["runs"]:
        key = (run["task"], run["seed"])
        if key not in theirs or not compared(a, b, run["task"]):
            continue
        x, y = fingerprint(run), fingerprint(theirs[key])
        if x is not None and y is not None and same_run(x, y):
            found.append(key)
    return sorted(found)


def shared_with(
    entry: Entry, entries: Mapping[str, Entry], exclude: tuple[str, ...] = ()
) -> dict[str, list[tuple[str, int]]]:
    """Every other entry of ``entries`` (a board's, by name; not named ``entry.name`` or in
    ``exclude``) that holds runs of ``entry``, with those runs."""
    out = {}
    for name, other in sorted(entries.items()):
        if name == entry.name or name in exclude:
            continue
        runs = shared_runs(entry, other)
        if runs:
            out[name] = runs
    return out
