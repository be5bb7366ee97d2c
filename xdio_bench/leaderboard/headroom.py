"""The headroom rule (docs/headroom.md): which tasks a track ranks. A task tests correspondence
learning in a track where its ceiling (the best state map) beats that track's best learning-free
map by at least HEADROOM_MARGIN; a task that does not is shown, never ranked."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from xdio_bench import entries as registry
from xdio_bench.leaderboard.validate import Entry

RANKED_PROTOCOL = "anonymous"
# Per protocol, the entries that learn nothing (xdio_bench/entries.py), ``random`` (the floor)
# among them: in the anonymous protocol what a method can build without names (identity and
# moment-matching act on the shuffled columns there); in the named one also the maps that read
# state names, the documented meaning of each dimension and the task id.
LEARNING_FREE = registry.LEARNING_FREE
NO_LEARNING_REFERENCES = tuple(m for m in LEARNING_FREE["named"] if m != "random")
# The paper's four methods: a task where every one of them has an entry within SATURATION of
# its ceiling is marked saturated in that track (it no longer separates them).
PAPER_METHODS = registry.PAPER_METHODS
SATURATION = 0.05
# The one rule of what the board ranks (leaderboard/SCHEMA.md):
# a task tests correspondence learning where the best state map (the ceiling) beats every map
# that learns nothing by at least this much. A task that does not is shown, never ranked.
HEADROOM_MARGIN = 0.3
CEILING_REFERENCE = registry.CEILING
RANDOM_POLICY = "random policy"  # the normalised score's 0: no map, no imitation
NOT_TESTING = "the task does not test correspondence (headroom < {margin})"


@dataclass(frozen=True)
class HeadroomRow:
    """One task's headroom in one track (:func:`headroom_rows`); mean scores."""

    floor: float | None  # random's
    best_no_learning: str  # the best learning-free entry, or the random policy
    best_no_learning_score: float
    ceiling: float
    ceiling_from: str  # ground-truth, or self-demo where the task has no ceiling yet
    self_demo: float | None
    headroom: float  # ceiling − best_no_learning_score
    tests_correspondence: bool | None  # None: no ceiling yet (self-demo only bounds it)
    saturated: bool  # every paper method within SATURATION of the ceiling


def headroom_rows(entries: Iterable[Entry], protocol: str, tasks: Iterable[str]) -> dict[str, HeadroomRow]:
    """Per task of ``tasks`` with a ceiling or a self-demo entry, in ``protocol``'s track: the
    floor (``random``), the best learning-free entry of that track (LEARNING_FREE, and the random
    policy, whose score is 0), the ceiling (``ground-truth``, the best state map, where the task
    has one; else self-demo, an upper bound on it), whether the ceiling clears the best
    learning-free map by HEADROOM_MARGIN, and whether every paper method present is within
    SATURATION of the ceiling. Recomputed means of the default settings' entries."""
    entries = list(entries)

    def means(method: str, in_track: bool = True) -> dict[str, float]:
        out: dict[str, float] = {}
        for e in entries:
            if e.method == method and e.default_setting and (e.protocol == protocol or not in_track):
                out.update({t: row["mean"] for t, row in e.summary.items() if "mean" in row})
        return out

    free = {m: means(m) for m in LEARNING_FREE[protocol]}
    # the ceilings and the oracle are privileged: the same entries bound both tracks
    floor, ceiling, self_demo = free["random"], means(CEILING_REFERENCE, False), means("self-demo", False)
    paper = {m: means(m) for m in PAPER_METHODS}
    rows = {}
    for task in tasks:
        # The score's own zero is the uniform-random policy: learning-free, and on every task.
        scored = {RANDOM_POLICY: 0.0, **{m: v[task] for m, v in free.items() if task in v}}
        top = ceiling.get(task, self_demo.get(task))
        if top is None:
            continue
        best = max(scored, key=lambda m: scored[m])
        methods = [v[task] for v in paper.values() if task in v]
        rows[task] = HeadroomRow(
            floor=floor.get(task),
            best_no_learning=best,
            best_no_learning_score=scored[best],
            ceiling=top,
            ceiling_from=CEILING_REFERENCE if task in ceiling else "self-demo",
            self_demo=self_demo.get(task),
            headroom=top - scored[best],
            # without a ceiling, self-demo only bounds it: the verdict stays open
            tests_correspondence=(top - scored[best] >= HEADROOM_MARGIN) if task in ceiling else None,
            # only where the track ranks the task: near a ceiling that is itself near 0 is no feat
            saturated=len(methods) == len(PAPER_METHODS)
            and task in ceiling
            and top - scored[best] >= HEADROOM_MARGIN
            and all(top - m <= SATURATION for m in methods),
        )
    return rows


def untested_reasons(rows: dict[str, HeadroomRow]) -> dict[str, str]:
    """The tasks of ``rows`` the headroom rule says do not test correspondence (marked †, never
    ranked in that track), with the reason in words."""
    return {
        task: (
            f"ceiling {r.ceiling:.2f} ({r.ceiling_from}) − `{r.best_no_learning}` "
            f"{r.best_no_learning_score:.2f} (learns nothing) = {round(r.headroom, 2) + 0.0:.2f} "
            f"< {HEADROOM_MARGIN}"
        )
        for task, r in rows.items()
        if r.tests_correspondence is False
    }
