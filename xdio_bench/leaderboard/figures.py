"""The web board's figures, matplotlib SVGs written byte-stable (a fixed id salt, no date): each
task's scores with their intervals, a dial's curves, the performance profile and probability of
improvement over the ranked tasks (rliable's forms), and the K and M sweeps."""

from __future__ import annotations

import io
from typing import Any

import numpy as np

from xdio_bench import entries as registry
from xdio_bench.leaderboard.board import Board, task_ids
from xdio_bench.leaderboard.headroom import RANKED_PROTOCOL
from xdio_bench.leaderboard.validate import Entry

TRACK_COLOURS = {"zero-shot": "#1f77b4", "adapted": "#d62728", "oracle": "#7f7f7f", "unknown": "#9467bd"}
TAU = np.linspace(-0.25, 1.25, 121)


def short(task: str) -> str:
    """``xDIO/M-R2R-v0`` -> ``M-R2R-v0``."""
    return task.split("/")[1]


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


def method_colours(names: list[str]) -> dict[str, str]:
    """A colour per method that is the same in every figure: the benchmark's methods by their
    place in xdio_bench/entries.py, any other in order after them (matplotlib's C0..C9)."""
    known = registry.names("paper", "later", "ablation")
    others = [n for n in names if n not in known]
    return {n: f"C{(known.index(n) if n in known else len(known) + others.index(n)) % 10}" for n in names}


def dial_figure(table: dict[str, Any]) -> bytes | None:
    """One line per method (mean score per level, IQM interval shaded), the ceiling and the best
    learning-free map drawn: the web board's figure of a dial."""
    import matplotlib.pyplot as plt

    levels = table["level_ids"]
    refs = table["references"]
    if not table["curves"] and not any(refs.values()):
        return None
    x = np.arange(len(levels))
    colours = method_colours(list(table["curves"]))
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
        ax.plot(x, mean, "o-", lw=1.5, ms=3, label=name, color=colours[name])
        ax.fill_between(x, low, high, color=colours[name], alpha=0.15, lw=0)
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
