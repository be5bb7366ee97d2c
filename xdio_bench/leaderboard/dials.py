"""The dials' curves and where each method breaks (docs/dials.md), recomputed from the board's
per-seed scores like every other figure it shows.

Per dial (``xdio_bench.tasks.DIALS``), per track, and per level: the ceiling (``ground-truth``)
and the best learning-free map of that track (the headroom rule's, ``headroom.headroom_rows``).
Per method entry of the track with runs on the dial's own levels (default settings; the
learning-free maps are the reference, not curves; an entry on the board's task alone is not a
curve): its mean score per level, IQM with 95 % interval, and its *retained headroom*

    r = (score − best learning-free) / (ceiling − best learning-free),

on the levels that test correspondence in that track (headroom ≥ HEADROOM_MARGIN; a level a map
that learns nothing solves has nothing to retain). Two summaries, each with a 95 % bootstrap
interval (seeds resampled within each level, the references held fixed: they are the dial's
axes, not the method's):

* ``area``: the mean of r over those levels (the area under the retained-headroom curve with the
  levels evenly spaced, divided by the dial's length: 1 keeps all the headroom everywhere);
* ``breaking_point``: the first level at which r < BREAK_AT; ``None`` when no level breaks the
  method (it holds to the dial's end).

A method without runs on every testing level has no summaries (``missing`` names the levels),
and neither has any method while a level lacks its ceiling or one of the learning-free maps the
dials suite runs there (``unreferenced_levels``).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

import numpy as np

from xdio_bench.evaluation.anonymity import settings_protocol
from xdio_bench.leaderboard.board import Board
from xdio_bench.leaderboard.headroom import HEADROOM_MARGIN, LEARNING_FREE, RANKED_PROTOCOL, headroom_rows
from xdio_bench.leaderboard.markdown import competition_ranks
from xdio_bench.tasks import DIALS, board_tasks, dial_labels, get_task

BREAK_AT = 0.5
N_RESAMPLES = 2000


@functools.cache
def declared_free(protocol: str) -> Mapping[str, frozenset[str]]:
    """Per level (task id): the learning-free maps the dials suite runs there in ``protocol``
    (the shipped suite, expanded once per process: every dial table of a board reads it; read-only,
    so no caller can change what the next one reads)."""
    from xdio_bench.experiments.suites import expand, load_suite

    out: dict[str, set[str]] = {}
    for unit in expand(load_suite("dials")):
        if unit.method in LEARNING_FREE[protocol] and settings_protocol(unit.settings) == protocol:
            out.setdefault(get_task(unit.task).env_id, set()).add(unit.method)
    return MappingProxyType({level: frozenset(methods) for level, methods in out.items()})


def _level_scores(per_seed: dict[int, list[float]]) -> np.ndarray:
    """Per-seed task scores (mean over inference splits), seeds in order."""
    return np.array([np.mean(per_seed[s]) for s in sorted(per_seed)], dtype=np.float64)


def _summaries(retained: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Area and breaking point (level index; len(levels) when none breaks) of each row of
    retained headroom (rows: curves, columns: testing levels)."""
    area = retained.mean(axis=1)
    below = retained < BREAK_AT
    breaking = np.where(below.any(axis=1), below.argmax(axis=1), retained.shape[1])
    return area, breaking


def dial_table(board: Board, dial: str, protocol: str = RANKED_PROTOCOL) -> dict[str, Any]:
    """The references per level and every method's curve and summaries on ``dial``."""
    keys, labels = DIALS[dial], dial_labels(dial)
    levels = [get_task(k).env_id for k in keys]
    label = dict(zip(levels, labels))
    refs = headroom_rows(board.entries.values(), protocol, levels)
    # A level without its ceiling, or without a run of every learning-free map the dials suite
    # declares there for this track, leaves every summary open: its axes are not drawn yet.
    free_entries = {
        (e.method, t) for e in board.track(protocol).values() if e.method in LEARNING_FREE[protocol] for t in e.summary
    }
    declared = declared_free(protocol)
    unreferenced = [
        t for t in levels if t not in refs or any((method, t) not in free_entries for method in declared.get(t, ()))
    ]
    testing = [t for t in levels if t in refs and refs[t].headroom >= HEADROOM_MARGIN]
    references: dict[str, Any] = {
        t: {
            "ceiling": refs[t].ceiling,
            "best_no_learning": refs[t].best_no_learning,
            "best_no_learning_score": refs[t].best_no_learning_score,
            "headroom": refs[t].headroom,
            "tests_correspondence": t in testing,
        }
        if t in refs
        else None
        for t in levels
    }
    # A curve is an entry with runs on the dial's own levels: one on the board's task alone (an
    # ablation on M-R2R, say) is a cell of the board, not a curve.
    board_ids = {task.env_id for task in board_tasks()}
    own = [t for t in levels if t not in board_ids]
    curves = {}
    for name, entry in board.track(protocol).items():
        if entry.method in LEARNING_FREE[protocol] or not any(t in entry.per_seed for t in own):
            continue
        per_level = {
            t: {k: entry.summary[t][k] for k in ("mean", "iqm", "iqm_ci_low", "iqm_ci_high", "n_seeds")}
            for t in levels
            if "mean" in entry.summary.get(t, {})
        }
        retained = {
            t: (per_level[t]["mean"] - references[t]["best_no_learning_score"]) / references[t]["headroom"]
            for t in testing
            if t in per_level
        }
        missing = [t for t in testing if t not in per_level] + unreferenced
        curve: dict[str, Any] = {
            "method": entry.method,
            "levels": per_level,
            "retained": retained,
            "missing": missing,
            "area": None,
            "area_ci": None,
            "breaking_point": None,
            "breaking_point_ci": None,
        }
        if testing and not missing:
            # Bootstrap: each level's seeds resampled with replacement, independently.
            rng = np.random.default_rng(0)
            columns = []
            for t in testing:
                scores = _level_scores(entry.per_seed[t])
                picks = rng.integers(0, len(scores), (N_RESAMPLES, len(scores)))
                best, room = references[t]["best_no_learning_score"], references[t]["headroom"]
                columns.append((scores[picks].mean(axis=1) - best) / room)
            area, breaking = _summaries(np.stack(columns, axis=1))
            point_area, point_break = _summaries(np.array([[retained[t] for t in testing]]))

            def level_of(i):
                return None if i >= len(testing) else label[testing[int(i)]]

            curve.update(
                area=float(point_area[0]),
                area_ci=[float(x) for x in np.percentile(area, [2.5, 97.5])],
                breaking_point=level_of(point_break[0]),
                breaking_point_ci=[
                    level_of(np.percentile(breaking, q, method="lower" if q < 50 else "higher")) for q in (2.5, 97.5)
                ],
            )
        curves[name] = curve
    # Ranked by area like a task's cells by IQM (ties share a rank; no area, no rank), best
    # first; a curve without summaries after every curve with them.
    ranks = competition_ranks({n: c["area"] for n, c in curves.items() if c["area"] is not None})
    for name, curve in curves.items():
        curve["rank"] = ranks.get(name)
    ranked = sorted(curves, key=lambda n: np.inf if curves[n]["area"] is None else -curves[n]["area"])
    return {
        "dial": dial,
        "protocol": protocol,
        "levels": list(keys),
        "level_ids": levels,
        "labels": list(labels),
        "testing_levels": [label[t] for t in testing],
        "unreferenced_levels": [label[t] for t in unreferenced],
        "references": references,
        "curves": {n: curves[n] for n in ranked},
        "break_at": BREAK_AT,
    }


def dial_tables(board: Board, protocol: str = RANKED_PROTOCOL) -> dict[str, dict[str, Any]]:
    return {dial: dial_table(board, dial, protocol) for dial in DIALS}


def _num(x: float | None) -> str:
    return "—" if x is None else f"{x:.2f}"


def summary_texts(curve: dict[str, Any]) -> tuple[str, str]:
    """A curve's area and breaking point with their intervals, as the tables print them."""
    if curve["area"] is None:
        return "—", "—"
    low, high = curve["area_ci"]
    return (
        f"{curve['area']:.2f} [{low:.2f}, {high:.2f}]",
        (curve["breaking_point"] or "none") + " [" + ", ".join(b or "none" for b in curve["breaking_point_ci"]) + "]",
    )


def dial_markdown(table: dict[str, Any], figure: str | None = None) -> str:
    """One dial of docs/results.md: the references and every curve's IQM per level, then the
    retained headroom per level with the two summaries (``xdio-bench dials`` prints the same)."""
    levels, refs, curves = table["level_ids"], table["references"], table["curves"]
    head = "| | " + " | ".join(f"{lab} ({key})" for lab, key in zip(table["labels"], table["levels"])) + " |"
    rule = "|---|" + "---|" * len(levels)
    out = [f"### {table['dial']} ({table['protocol']} track)", ""]
    if figure:
        out += [f"![{table['dial']}]({figure})", ""]
    out += [
        "Normalised score, IQM [95 % CI] (the references: their mean).",
        "",
        head,
        rule,
        "| ceiling (ground-truth) | " + " | ".join(_num(refs[t]["ceiling"]) if refs[t] else "—" for t in levels) + " |",
        "| best learning-free | "
        + " | ".join(
            f"{refs[t]['best_no_learning_score']:.2f} {refs[t]['best_no_learning']}" if refs[t] else "—" for t in levels
        )
        + " |",
    ]
    for name, c in curves.items():
        rows = c["levels"]
        out.append(
            f"| {name} | "
            + " | ".join(
                f"{rows[t]['iqm']:.2f} [{rows[t]['iqm_ci_low']:.2f}, {rows[t]['iqm_ci_high']:.2f}] "
                f"({rows[t]['n_seeds']})"
                if t in rows
                else "—"
                for t in levels
            )
            + " |"
        )
    out += [
        "",
        f"Retained headroom r per level († a level a map that learns nothing solves: headroom "
        f"< {HEADROOM_MARGIN}, not counted), its area and the breaking point (the first level with "
        f"r < {table['break_at']}), 95 % bootstrap intervals; ranked by area.",
        "",
        "| | " + " | ".join(table["labels"]) + " | area [95 % CI] | breaks [95 % CI] |",
        "|---|" + "---|" * (len(levels) + 2),
        "| headroom | "
        + " | ".join(
            (_num(refs[t]["headroom"]) + ("" if refs[t]["tests_correspondence"] else " †")) if refs[t] else "—"
            for t in levels
        )
        + " | | |",
    ]
    for name, c in curves.items():
        area, breaks = summary_texts(c)
        out.append(f"| {name} | " + " | ".join(_num(c["retained"].get(t)) for t in levels) + f" | {area} | {breaks} |")
    if table["unreferenced_levels"]:
        out += [
            "",
            "No summaries yet: the ceiling or a learning-free map of the dials suite has no run on "
            + ", ".join(table["unreferenced_levels"])
            + ".",
        ]
    elif missing := {n: c["missing"] for n, c in curves.items() if c["missing"]}:
        out += [
            "",
            "No summaries yet for "
            + "; ".join(f"{n} (no runs on {', '.join(get_task(m).key for m in ms)})" for n, ms in missing.items())
            + ".",
        ]
    return "\n".join(out) + "\n"
