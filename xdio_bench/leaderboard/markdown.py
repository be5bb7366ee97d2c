"""The Markdown board (``leaderboard/README.md``) and the web board's table download: the tracks'
tables, their marks and legends, the headroom tables, the tolerance profiles, the oracles and other
settings, and the invalid entries."""

from __future__ import annotations

from typing import Any

from xdio_bench.leaderboard.board import (
    MARKS,
    RANKED_PROTOCOL,
    UNTESTED_LEGEND,
    UNTESTED_MARK,
    Board,
    task_ids,
    untested_tasks,
)
from xdio_bench.leaderboard.headroom import CEILING_REFERENCE, HEADROOM_MARGIN, LEARNING_FREE, SATURATION
from xdio_bench.leaderboard.tolerance import _tolerance_lines
from xdio_bench.leaderboard.validate import MIN_SEEDS, Entry


def legend(board: Board) -> list[tuple[str, str]]:
    """(mark, meaning) of each mark the tracks' tables carry, once each: † where a track marks a
    column, then the cells' marks in MARKS order."""
    used = {
        m
        for p in (RANKED_PROTOCOL, "named")
        for e in board.track(p).values()
        for t in task_ids()
        for m in board.marks(e, t)
    }
    out = [(UNTESTED_MARK, UNTESTED_LEGEND)] if any(untested_tasks(board, p) for p in LEARNING_FREE) else []
    return out + [(mark, meaning) for mark, meaning in MARKS.values() if mark in used]


def competition_ranks(values: dict[str, float]) -> dict[str, int]:
    """Name -> rank, highest value first (1 is best). Tied values share a rank and the next one
    skips (1, 2, 2, 4: standard competition ranking). A tie is on the exact float, not on its
    printed decimals: every viewer recomputes the same float, and values that print alike may
    still rank apart."""
    return {n: 1 + sum(other > v for other in values.values()) for n, v in values.items()}


def cell_text(entry: Entry, task: str, marks: list[str] | tuple[str, ...] = ()) -> str:
    """A Markdown cell: the recomputed statistics, then ``marks`` (Board.marks)."""
    row = entry.summary.get(task)
    if row is None:
        return ""
    if "mean" not in row:
        return "n/a"
    text = (
        f"{row['iqm']:.2f} [{row['iqm_ci_low']:.2f}, {row['iqm_ci_high']:.2f}] "
        f"({row['success_rate']:.0%}, n={row['n_seeds']})"
    )
    if row.get("progress") is not None:
        text += f", {row['progress']:.0%} of the way"
    if row.get("map_error") is not None:
        text += f", {100 * row['map_error']:.1f} cm"
    return " ".join([text, *marks])


def _table(board: Board, entries: dict[str, Entry], untested: dict[str, str], label: bool) -> list[str]:
    tasks = task_ids()
    lines = [
        "| entry | track | "
        + " | ".join(t.split("/")[1] + (f" {UNTESTED_MARK}" if t in untested else "") for t in tasks)
        + " |",
        "|---|---|" + "---|" * len(tasks),
    ]
    for name, e in entries.items():
        title = f"{name} ({e.variation})" if label and e.variation else name
        lines.append(f"| {title} | {e.track} | " + " | ".join(cell_text(e, t, board.marks(e, t)) for t in tasks) + " |")
    return lines


TRACK_TITLES = {
    "anonymous": (
        "Anonymous protocol (ranked): each method is handed both domains' body dimensions in a seeded "
        "order under neutral labels, without the task id (docs/specification.md §5)."
    ),
    "named": (
        "Named protocol (a track of its own, ranked apart): methods are handed the state names, the "
        "documented order and the task id, so maps that read them count as learning-free here."
    ),
}


def _headroom_lines(board: Board, protocol: str) -> list[str]:
    room = board.headroom(protocol)
    if not room:
        return []

    def num(x: float | None) -> str:
        return "—" if x is None else f"{x:.2f}"

    verdict = {True: "yes", False: "no", None: "no ceiling yet"}
    lines = [
        "",
        f"Headroom in the {protocol} track (mean scores), the rule of what it ranks: a task tests "
        f"correspondence learning there where its ceiling beats that track's best learning-free map "
        f"({', '.join(f'`{m}`' for m in LEARNING_FREE[protocol])}, the random policy) by ≥ {HEADROOM_MARGIN}; "
        f"saturated: every paper method within {SATURATION} of the ceiling. Ceiling: `{CEILING_REFERENCE}` "
        "(the best state map known, privileged; how it is built on each task: docs/headroom.md); "
        "without one, self-demo only bounds it and the verdict stays open.",
        "",
        "| task | floor (random) | best learning-free | ceiling | self-demo | headroom | tests correspondence |",
        "|---|---|---|---|---|---|---|",
    ]
    for task, r in room.items():
        tested = verdict[r.tests_correspondence] + (", saturated" if r.saturated else "")
        lines.append(
            f"| {task.split('/')[1]} | {num(r.floor)} | `{r.best_no_learning}` "
            f"{r.best_no_learning_score:.2f} | {r.ceiling:.2f} ({r.ceiling_from}) | "
            f"{num(r.self_demo)} | {round(r.headroom, 2) + 0.0:.2f} | {tested} |"
        )
    return lines


def _track_lines(board: Board, protocol: str) -> list[str]:
    untested = untested_tasks(board, protocol)
    entries = board.track(protocol)
    lines = ["", f"## {protocol.capitalize()} track", "", TRACK_TITLES[protocol], ""]
    lines += _table(board, entries, untested, label=False) if entries else ["(no entries yet)"]
    for task, why in untested.items():
        lines.append(
            f"{UNTESTED_MARK} {task.split('/')[1]}: not ranked in the {protocol} track — it does not test "
            f"correspondence learning there: {why}."
        )
    return lines + _headroom_lines(board, protocol)


BACKTICK, APOSTROPHE = "`", "'"


def render_markdown(board: Board) -> str:
    """leaderboard/README.md: the ranked (anonymous) track, the named track, the oracles, the
    other settings, invalid entries."""
    lines = [
        "# Leaderboard",
        "",
        "Generated by `xdio-bench leaderboard --out leaderboard/README.md` from the entries in "
        "`results/` and `cards/`; every figure is recomputed from the per-episode returns "
        "(`leaderboard/SCHEMA.md`). The web version: `xdio-bench leaderboard --html DIR`.",
        "",
        "Cells: IQM of the normalised score over (seed, inference task) with its 95 % stratified "
        "bootstrap interval (success rate, number of seeds), and the map's ground-truth error where "
        "one exists (fingertip for the arms, torso for the ants). Track column: `zero-shot` methods use "
        "the proxy tasks only, `adapted` ones also the expert's inference-task states (method card). "
        "A cell of a track's table is ranked where its task tests correspondence learning in that track, "
        f"with seeds 0..N-1, N ≥ {MIN_SEEDS}, and no failed run; one shown but not ranked carries one "
        "mark per reason.",
    ]
    marks = legend(board)
    lines += ["", "Marks:", "", *(f"* {mark} {meaning}." for mark, meaning in marks)] if marks else []
    lines += _track_lines(board, RANKED_PROTOCOL)
    lines += _track_lines(board, "named")
    lines += _tolerance_lines(board.root) if board.root is not None else []
    if board.oracles:
        lines += [
            "",
            "Oracles and ceilings (handed the agent's hidden demos, or reading both domains' physics; never ranked):",
            "",
        ]
        lines += _table(board, board.oracles, {}, label=True)
    if board.other:
        lines += ["", "Other settings (the figures' variations of K and M; not ranked with the tables above):", ""]
        lines += _table(board, board.other, {}, label=True)
    if board.invalid:
        lines += ["", "Invalid entries (not shown):", ""]
        # a reason quotes the file (a method_spec, a key): shown as code, never as Markdown
        lines += [
            f"* `{name}`: `{reason.replace(BACKTICK, APOSTROPHE)}`" for name, reason in sorted(board.invalid.items())
        ]
    return "\n".join(lines) + "\n"


def table_rows(board: Board) -> list[dict[str, Any]]:
    """One row per (entry, task) with a scored run: the CSV/JSON download of the web board."""
    rows = []
    for name, e in board.entries.items():
        for task in task_ids():
            row = e.summary.get(task)
            if not row or "mean" not in row:
                continue
            why = board.rank_status(e, task)
            rows.append(
                {
                    "entry": name,
                    "method": e.method,
                    "track": e.track,
                    "protocol": e.protocol,
                    "setting": e.variation or "default",
                    "task": task,
                    "iqm": row["iqm"],
                    "iqm_ci_low": row["iqm_ci_low"],
                    "iqm_ci_high": row["iqm_ci_high"],
                    "mean": row["mean"],
                    "std": row["std"],
                    "success_rate": row["success_rate"],
                    "progress": row.get("progress"),
                    "map_error_m": row["map_error"],
                    "n_seeds": row["n_seeds"],
                    "n_failed": row["n_failed"],
                    "ranked": why is None,
                    "not_ranked_because": why or "",
                }
            )
    return rows
