"""The static web board: ``xdio-bench leaderboard --html DIR``.

Plain files (HTML, SVG, CSV, JSON, one small vanilla-JS file), so the board opens from
``file://`` and from any static host. Pages come from the jinja2 templates beside this module
(``templates/``); figures are matplotlib SVGs; every number is the recomputed one of
:mod:`xdio_bench.leaderboard.validate`. Renders of an entry (``--media DIR``:
``DIR/<entry>/*.mp4|*.gif|*.png``, the convention of ``xdio-bench render``) are copied onto its page.
"""

from __future__ import annotations

import csv
import io
import json
import shutil
from pathlib import Path
from typing import Any

from xdio_bench._io import atomic_write_bytes
from xdio_bench.evaluation.anonymity import file_suffix
from xdio_bench.evaluation.diagnose import DISTORTIONS
from xdio_bench.leaderboard.board import UNTESTED_MARK, Board, headroom, task_ids, untested_tasks
from xdio_bench.leaderboard.dials import BREAK_AT, dial_tables
from xdio_bench.leaderboard.figures import (
    comparable,
    dial_figure,
    improvement_figure,
    profile_figure,
    short,
    sweep_figure,
    task_figure,
)
from xdio_bench.leaderboard.headroom import HEADROOM_MARGIN, LEARNING_FREE, RANKED_PROTOCOL, SATURATION
from xdio_bench.leaderboard.markdown import competition_ranks, legend, table_rows
from xdio_bench.leaderboard.tolerance import UNRECORDED_PROFILE, tolerance
from xdio_bench.leaderboard.validate import MIN_SEEDS, Entry
from xdio_bench.tasks import DIALS, get_task

HERE = Path(__file__).parent
MEDIA_SUFFIXES = (".mp4", ".gif", ".png", ".webm")
# A spreadsheet evaluates a text cell that starts with one of these as a formula (OWASP, "CSV
# injection"): =HYPERLINK(...) in a method name would be a live link in whoever opens the download.
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def inert(value: Any) -> Any:
    """``value`` as a CSV cell that no spreadsheet evaluates: a text that starts like a formula
    gets a leading ``'`` (the OWASP rule); numbers, booleans and None are written as they are,
    so a negative score stays a number. The JSON download is data and stays raw."""
    if isinstance(value, str) and value.startswith(FORMULA_STARTS):
        return "'" + value
    return value


def _env():
    import jinja2

    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(HERE / "templates"),
        autoescape=jinja2.select_autoescape(["html", "j2"]),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    env.filters["short"] = short
    env.filters["f2"] = lambda v: "" if v is None else f"{v:.2f}"
    env.filters["f3"] = lambda v: "" if v is None else f"{v:.3f}"
    env.filters["pct"] = lambda v: "" if v is None else f"{v:.0%}"
    return env


def _media(name: str, media: Path | None, out: Path) -> list[dict[str, str]]:
    """Copy ``media/<name>/*`` renders onto the site; their links (nothing if there are none)."""
    if media is None or not (Path(media) / name).is_dir():
        return []
    found = []
    for src in sorted((Path(media) / name).iterdir()):
        # a link would copy a file from anywhere onto a public site: renders are plain files
        if src.is_file() and not src.is_symlink() and src.suffix.lower() in MEDIA_SUFFIXES:
            dest = out / "media" / name / src.name
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, dest)
            found.append(
                {
                    "href": f"../media/{name}/{src.name}",
                    "name": src.name,
                    "kind": "video" if src.suffix.lower() in (".mp4", ".webm") else "image",
                }
            )
    return found


def _cell(board: Board, e: Entry, task: str, ranks: dict[tuple[str, str], int]) -> dict[str, Any] | None:
    row = e.summary.get(task)
    if row is None:
        return None
    if "mean" not in row:
        return {"na": True}
    return {
        "na": False,
        "row": row,
        "rank": ranks.get((e.name, task)),
        "why": board.rank_status(e, task),
        "marks": board.marks(e, task),
    }


def _level_cell(e: Entry, level: str) -> dict[str, Any]:
    """An entry's row on a dial level (not a board column: shown on its page, never ranked)."""
    row = e.summary[level]
    if "mean" not in row:
        return {"na": True}
    return {"na": False, "row": row, "rank": None, "why": "a dial level (the board's Dials section)", "marks": []}


def ranks_of(board: Board) -> dict[tuple[str, str], int]:
    """(entry, task) -> rank by IQM among the ranked cells of that task in the entry's track (1
    is best; ``competition_ranks``: ties on the exact recomputed IQM share a rank)."""
    ranks = {}
    for track in (board.main, board.named):  # each track ranks its own cells
        for task in task_ids():
            iqms = {n: e.summary[task]["iqm"] for n, e in track.items() if board.rank_status(e, task) is None}
            ranks.update({(n, task): r for n, r in competition_ranks(iqms).items()})
    return ranks


def write_site(board: Board, out: Path, media: Path | None = None) -> Path:
    """Write the web board into ``out``; return the path of its index.html."""
    import matplotlib

    matplotlib.use("Agg")
    out = Path(out)
    (out / "entries").mkdir(parents=True, exist_ok=True)
    (out / "figures").mkdir(exist_ok=True)
    env = _env()
    tasks = task_ids()
    ranks = ranks_of(board)

    figures = []
    for task in tasks:
        svg = task_figure(board, task)
        if svg:
            path = f"figures/task-{short(task)}.svg"
            atomic_write_bytes(out / path, svg)
            figures.append(
                {
                    "src": path,
                    "caption": f"{short(task)}: IQM and 95 % CI per entry (protocol setting; "
                    "hollow: shown, not ranked; grey: oracle)",
                }
            )
    aggregates, compared = [], {}
    for protocol in (RANKED_PROTOCOL, "named"):
        agg_tasks, agg_entries = compared[protocol] = comparable(board, protocol)
        suffix = file_suffix(protocol)
        aggregates += [
            (
                f"profile{suffix}",
                profile_figure(agg_tasks, agg_entries),
                f"{protocol.capitalize()} track: performance profiles over the tasks that test correspondence "
                "learning there and have entries: " + ", ".join(short(t) for t in agg_tasks),
            ),
            (
                f"improvement{suffix}",
                improvement_figure(agg_tasks, agg_entries),
                f"{protocol.capitalize()} track: probability of improvement P(row > column) over the same tasks",
            ),
        ]
    agg_tasks = compared[RANKED_PROTOCOL][0]
    for name, svg, caption in (
        *aggregates,
        (
            "score-vs-K",
            sweep_figure(board, "num_demos", 200, "inference demos K"),
            "Score against the number of inference demos K",
        ),
        (
            "score-vs-M",
            sweep_figure(board, "num_proxy", 4, "proxy tasks M"),
            "Score against the number of proxy tasks M",
        ),
    ):
        if svg:
            atomic_write_bytes(out / f"figures/{name}.svg", svg)
            figures.append({"src": f"figures/{name}.svg", "caption": caption})

    dials = []
    for protocol in (RANKED_PROTOCOL, "named"):
        for name, dial in dial_tables(board, protocol).items():
            if not dial["curves"]:
                continue
            svg, src = dial_figure(dial), f"figures/dial-{name}{file_suffix(protocol)}.svg"
            if svg:
                atomic_write_bytes(out / src, svg)
            dials.append(
                {
                    "table": dial,
                    "src": src if svg else None,
                    "levels": dial["level_ids"],
                    "ranks": {n: c["rank"] for n, c in dial["curves"].items()},
                }
            )

    rows = table_rows(board)
    atomic_write_bytes(out / "leaderboard.json", (json.dumps(rows, indent=1) + "\n").encode())
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]) if rows else ["entry"])
    writer.writeheader()
    writer.writerows({k: inert(v) for k, v in row.items()} for row in rows)
    atomic_write_bytes(out / "leaderboard.csv", buffer.getvalue().encode())
    for asset in ("board.js", "board.css"):
        atomic_write_bytes(out / asset, (HERE / "static" / asset).read_bytes())

    groups = [
        ("main", "Anonymous protocol (ranked)", board.main),
        ("named", "Named protocol (ranked apart)", board.named),
        ("oracle", "Oracles and ceilings (hidden data or privileged physics; never ranked)", board.oracles),
        ("other", "Other settings (not ranked)", board.other),
    ]
    table = []
    for group, _, entries in groups:
        for name, e in entries.items():
            table.append({"name": name, "e": e, "group": group, "cells": [_cell(board, e, t, ranks) for t in tasks]})
    profiles, bad_profiles = tolerance(board.root) if board.root is not None else ({}, {})
    untested_by = {p: untested_tasks(board, p) for p in LEARNING_FREE}
    # one header for both tracks' rows: its † names the tracks the task does not test correspondence in
    untested_in = {t: [p for p, marked in untested_by.items() if t in marked] for t in tasks}
    index = env.get_template("index.html.j2").render(
        tasks=tasks,
        untested_in=untested_in,
        untested_mark=UNTESTED_MARK,
        legend=legend(board),
        table=table,
        figures=figures,
        invalid=board.invalid,
        min_seeds=MIN_SEEDS,
        comparable_tasks=agg_tasks,
        margin=HEADROOM_MARGIN,
        saturation=SATURATION,
        headrooms={p: headroom(board, p) for p in LEARNING_FREE},
        learning_free=LEARNING_FREE,
        untested_by=untested_by,
        dials=dials,
        break_at=BREAK_AT,
        profiles=profiles,
        bad_profiles=bad_profiles,
        distortions=DISTORTIONS,
        unrecorded_profile=UNRECORDED_PROFILE,
    )
    atomic_write_bytes(out / "index.html", index.encode())

    page = env.get_template("entry.html.j2")
    # an entry's page shows its runs on the dials' own levels after the board's tasks
    levels = [t for t in dict.fromkeys(get_task(k).env_id for keys in DIALS.values() for k in keys) if t not in tasks]
    for name, e in board.entries.items():
        shown = [t for t in tasks + levels if t in e.summary]
        seeds = {t: sorted(e.per_seed[t].items()) for t in shown if t in e.per_seed}
        splits = {
            t: list(next(r["inference"] for r in e.results["runs"] if r["task"] == t and r["status"] == "ok"))
            for t in seeds
        }
        failed = [r for r in e.results["runs"] if r["status"] != "ok"]
        cells = {t: _cell(board, e, t, ranks) for t in tasks} | {t: _level_cell(e, t) for t in shown if t in levels}
        html = page.render(
            e=e,
            name=name,
            tasks=shown,
            seeds=seeds,
            splits=splits,
            cells=cells,
            failed=failed,
            media=_media(name, media, out),
            provenance=e.results["provenance"],
        )
        atomic_write_bytes(out / "entries" / f"{name}.html", html.encode())
    return out / "index.html"
