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

import numpy as np

from xdio_bench._io import atomic_write_bytes
from xdio_bench.evaluation.anonymity import file_suffix
from xdio_bench.evaluation.diagnose import DISTORTIONS
from xdio_bench.leaderboard.board import UNTESTED_MARK, Board, headroom, task_ids, untested_tasks
from xdio_bench.leaderboard.dials import BREAK_AT, dial_tables
from xdio_bench.leaderboard.headroom import HEADROOM_MARGIN, LEARNING_FREE, RANKED_PROTOCOL, SATURATION
from xdio_bench.leaderboard.markdown import competition_ranks, legend, table_rows
from xdio_bench.leaderboard.tolerance import UNRECORDED_PROFILE, tolerance
from xdio_bench.leaderboard.validate import MIN_SEEDS, Entry
from xdio_bench.tasks import DIALS, get_task

HERE = Path(__file__).parent
MEDIA_SUFFIXES = (".mp4", ".gif", ".png", ".webm")
TRACK_COLOURS = {"zero-shot": "#1f77b4", "adapted": "#d62728", "oracle": "#7f7f7f", "unknown": "#9467bd"}
TAU = np.linspace(-0.25, 1.25, 121)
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


def short(task: str) -> str:
    """``xDIO/M-R2R-v0`` -> ``M-R2R-v0``."""
    return task.split("/")[1]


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


# --- figures ----------------------------------------------------------------------------------


def _svg(fig) -> bytes:
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    # a fixed salt for the element ids (random by default): the same figure, the same bytes
    with plt.rc_context({"svg.hashsalt": "xdio_bench"}):
        fig.savefig(buffer, format="svg", bbox_inches="tight", metadata={"Date": None})
    plt.close(fig)
    return buffer.getvalue()


def task_figure(board: Board, task: str) -> bytes | None:
    """IQM with its 95 % interval of every default-setting entry on ``task`` (oracles in grey,
    cells shown but not ranked hollow)."""
    import matplotlib.pyplot as plt

    rows = [(n, e) for n, e in board.entries.items() if e.default_setting and "mean" in e.summary.get(task, {})]
    if not rows:
        return None
    rows.sort(key=lambda item: item[1].summary[task]["iqm"])
    fig, ax = plt.subplots(figsize=(5.5, 0.32 * len(rows) + 0.9))
    for i, (_name, e) in enumerate(rows):
        row, colour = e.summary[task], TRACK_COLOURS[e.track]
        ax.plot([row["iqm_ci_low"], row["iqm_ci_high"]], [i, i], color=colour, lw=2)
        ranked = board.rank_status(e, task) is None
        ax.plot(row["iqm"], i, "o", color=colour, mfc=colour if ranked or e.oracle else "white")
    ax.set_yticks(range(len(rows)), [n for n, _ in rows], fontsize=8)
    ax.axvline(1.0, color="#bbb", lw=0.8, ls="--")
    ax.axvline(0.0, color="#bbb", lw=0.8, ls=":")
    ax.set_xlabel("normalised score: IQM, 95 % CI (1 = expert, 0 = random)")
    ax.set_title(short(task), fontsize=10)
    return _svg(fig)


def dial_figure(table: dict[str, Any]) -> bytes | None:
    """One line per method (mean score per level, IQM interval shaded), the ceiling and the best
    learning-free map drawn: the web board's figure of a dial."""
    import matplotlib.pyplot as plt

    levels = table["level_ids"]
    refs = table["references"]
    if not table["curves"] and not any(refs.values()):
        return None
    x = np.arange(len(levels))
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    for label, key, style in (
        ("ceiling (ground-truth)", "ceiling", "--"),
        ("best learning-free map", "best_no_learning_score", ":"),
    ):
        ys = [refs[t][key] if refs[t] else np.nan for t in levels]
        ax.plot(x, ys, style, color="#444", lw=1.2, label=label)
    for name, curve in table["curves"].items():
        rows = curve["levels"]
        mean = [rows[t]["mean"] if t in rows else np.nan for t in levels]
        low = [rows[t]["iqm_ci_low"] if t in rows else np.nan for t in levels]
        high = [rows[t]["iqm_ci_high"] if t in rows else np.nan for t in levels]
        (line,) = ax.plot(x, mean, "o-", lw=1.5, ms=3, label=name)
        ax.fill_between(x, low, high, color=line.get_color(), alpha=0.15, lw=0)
    ax.set_xticks(x, [f"{lab}\n{key}" for lab, key in zip(table["labels"], table["levels"])], fontsize=6)
    ax.set_ylabel("normalised score (mean; IQM 95 % CI shaded)", fontsize=8)
    ax.set_title(f"{table['dial']} ({table['protocol']} track)", fontsize=10)
    ax.legend(fontsize=6, loc="lower left", ncol=2)
    fig.tight_layout()
    return _svg(fig)


def comparable(board: Board, protocol: str = RANKED_PROTOCOL) -> tuple[list[str], dict[str, Entry]]:
    """The tasks the headroom rule says test correspondence learning in ``protocol``'s track,
    less those that fewer than half as many of its entries have runs on as the best-covered one
    (a new task version that only the references have been run on would leave those alone to
    compare), and the entries with runs on every one of them: what the aggregate figures compare."""
    verdicts, track = board.verdicts(protocol), board.track(protocol)
    covered = {t: sum(t in e.per_seed for e in track.values()) for t in task_ids() if verdicts.get(t)}
    most = max(covered.values(), default=0)
    tasks = [t for t, n in covered.items() if n and 2 * n >= most]
    entries = {n: e for n, e in track.items() if tasks and all(t in e.per_seed for t in tasks)}
    return tasks, entries


def profile_figure(tasks: list[str], entries: dict[str, Entry]) -> bytes | None:
    """Performance profiles (rliable): the fraction of (task, seed, inference task) scores above
    τ, averaged over tasks."""
    import matplotlib.pyplot as plt

    if not entries:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    for name, e in entries.items():
        per_task = [np.array(list(e.per_seed[t].values())).ravel() for t in tasks]
        curve = np.mean([[np.mean(s > tau) for tau in TAU] for s in per_task], axis=0)
        ax.plot(TAU, curve, label=name)
    ax.set_xlabel("normalised score τ")
    ax.set_ylabel("fraction of runs with score > τ")
    ax.set_title(f"performance profiles over {', '.join(short(t) for t in tasks)}", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return _svg(fig)


def probability_of_improvement(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y) of two samples of per-seed scores (ties count half): the Mann-Whitney U / (n m)."""
    x, y = np.asarray(x)[:, None], np.asarray(y)[None, :]
    return float(np.mean((x > y) + 0.5 * (x == y)))


def improvement_matrix(tasks: list[str], entries: dict[str, Entry]) -> dict[str, dict[str, float]]:
    """Average over tasks of P(row > column) on the per-seed task scores (rliable's
    probability of improvement)."""

    def seeds(e: Entry, t: str) -> np.ndarray:
        return np.array([np.mean(v) for v in e.per_seed[t].values()])

    return {
        a: {
            b: float(np.mean([probability_of_improvement(seeds(ea, t), seeds(eb, t)) for t in tasks]))
            for b, eb in entries.items()
        }
        for a, ea in entries.items()
    }


def improvement_figure(tasks: list[str], entries: dict[str, Entry]) -> bytes | None:
    import matplotlib.pyplot as plt

    if len(entries) < 2:
        return None
    matrix = improvement_matrix(tasks, entries)
    names = list(entries)
    values = np.array([[matrix[a][b] for b in names] for a in names])
    fig, ax = plt.subplots(figsize=(0.6 * len(names) + 2, 0.5 * len(names) + 1.5))
    im = ax.imshow(values, cmap="RdBu", vmin=0, vmax=1)
    for i in range(len(names)):
        for j in range(len(names)):
            ax.text(j, i, f"{values[i, j]:.2f}", ha="center", va="center", fontsize=7)
    ax.set_xticks(range(len(names)), names, rotation=45, ha="right", fontsize=8)
    ax.set_yticks(range(len(names)), names, fontsize=8)
    ax.set_title("P(row > column), mean over tasks", fontsize=9)
    fig.colorbar(im, ax=ax, fraction=0.046)
    return _svg(fig)


def sweep_series(board: Board, key: str, full: int) -> dict[tuple[str, str], list[tuple[int, dict]]]:
    """(method, task) -> [(value of ``key``, recomputed row)] over the entries that differ from
    the protocol's setting in ``key`` only, plus the default entry of that method at ``full``."""
    series: dict[tuple[str, str], list[tuple[int, dict]]] = {}
    others = {"num_demos", "num_proxy", "alpha_iterations", "overrides"} - {key}
    for e in board.entries.values():
        if e.oracle or any(e.settings.get(k) not in (None, 0, {}, 200, 4) for k in others):
            continue
        value = e.settings.get(key)
        if value is None or value == full:
            continue
        for task, row in e.summary.items():
            if "mean" in row:
                series.setdefault((e.method, task), []).append((int(value), row))
    for e in board.main.values():
        for (method, task), points in series.items():
            if e.method == method and "mean" in e.summary.get(task, {}):
                points.append((full, e.summary[task]))
    return {k: sorted(v, key=lambda p: p[0]) for k, v in series.items() if len(v) >= 2}


def sweep_figure(board: Board, key: str, full: int, label: str) -> bytes | None:
    import matplotlib.pyplot as plt

    series = sweep_series(board, key, full)
    if not series:
        return None
    tasks = sorted({t for _, t in series})
    fig, axes = plt.subplots(1, len(tasks), figsize=(4.8 * len(tasks), 3.4), squeeze=False)
    for ax, task in zip(axes[0], tasks):
        for (method, t), points in sorted(series.items()):
            if t != task:
                continue
            xs = [p[0] for p in points]
            ys = np.array([p[1]["iqm"] for p in points])
            lo, hi = ys - [p[1]["iqm_ci_low"] for p in points], [p[1]["iqm_ci_high"] for p in points] - ys
            ax.errorbar(xs, ys, yerr=[lo, hi], marker="o", capsize=3, label=method)
        if key == "num_demos":
            ax.set_xscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("IQM normalised score (95 % CI)")
        ax.set_title(short(task), fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return _svg(fig)


# --- pages ------------------------------------------------------------------------------------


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
