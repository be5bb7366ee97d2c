"""The measured tables of docs/results.md, the two figures and the leaderboard table, rebuilt
from the leaderboard entries through the results loader (``leaderboard.validate``: format,
dataset hashes, summaries recomputed from the per-episode returns), never raw JSON.

``docs/results.md`` = ``docs/results_intro.md`` + the generated tables + ``docs/results_analysis.md``
(the prose lives in those two files); ``xdio-bench report`` rewrites it byte for byte.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from xdio_bench import entries

if TYPE_CHECKING:
    from xdio_bench.leaderboard import Board

TASKS = ["V-R2R", "V-R2W", "D-R2R", "M-R2R", "M-A2A", "M-A2C"]
# The legged tasks a correct map can solve (docs/headroom.md, "v1"); the paper never ran them.
V1_TASKS = ["M-A2A-v1", "M-A2C-v1"]
V1_ENTRIES = ["ground-truth", "self-demo", "proxy-replay", "shared-parts", "random", *entries.PAPER_METHODS]
# docs/specification.md §6: the paper's Table 1 (normalised by expert).
PAPER = {
    "xdio": [0.95, 0.93, 0.99, 0.96, 0.78, 1.00],
    "if": [0.32, 0.57, 0.48, 0.61, 0.09, 0.00],
    "cca": [0.16, 0.86, 0.47, 0.16, 0.30, 0.75],
    "cyclegan": [0.17, 0.72, 0.13, 0.12, 0.22, 0.80],
}
# The main table's rows: the oracle, the learning-free maps that apply to every v0 task, the
# paper's methods and the ablations (xdio_bench/entries.py)
MAIN_ENTRIES = [
    *entries.names("oracle"),
    "identity",
    "moment-matching",
    "shared-parts",
    "random",
    *entries.names("paper", "ablation"),
]
Entries = dict[str, dict[str, Any]]


def checked_board(board: Path) -> Board:
    """The board of ``board`` (``leaderboard/results``), every entry checked as ``submit`` checks
    it (an invalid entry is an error)."""
    from xdio_bench.evaluation.results import ResultsError
    from xdio_bench.leaderboard import collect

    checked = collect(Path(board).parent)
    if checked.invalid:
        name, reason = sorted(checked.invalid.items())[0]
        raise ResultsError(f"entry {name} is not valid: {reason}")
    return checked


def board_entries(checked: Board) -> Entries:
    """Entry name -> results, with every summary the recomputed one."""
    return {name: {**e.results, "summary": e.summary} for name, e in sorted(checked.entries.items())}


def load_board(board: Path, validate: bool = True) -> Entries:
    """Entry name -> results, for every ``*.json`` in ``board`` (``leaderboard/results``): checked
    as ``submit`` checks them, with every summary the recomputed one (``validate``; an invalid
    entry is an error), or only read through ``load_results`` (format checked)."""
    from xdio_bench.evaluation.results import load_results

    if not validate:
        return {p.stem: load_results(p) for p in sorted(Path(board).glob("*.json"))}
    return board_entries(checked_board(board))


def dial_figure_path(dial: str) -> str:
    """Where ``report`` draws a dial's figure, relative to docs/."""
    return f"figures/dial-{dial}.svg"


def dials_section(checked: Board) -> str:
    """The generated dials part of docs/results.md: every dial in the ranked track."""
    from xdio_bench.leaderboard.dials import dial_markdown, dial_tables

    parts = [
        "## The dials (docs/dials.md)",
        "",
        "Every level of every dial in the ranked (anonymous) track, recomputed from the entries' "
        "runs on the dials' levels (`xdio-bench dials` prints the same; `--protocol named` the "
        "named track).",
        "",
    ]
    parts += [dial_markdown(t, dial_figure_path(name)) for name, t in dial_tables(checked).items()]
    return "\n".join(parts) + "\n"


def named_track(entries: Entries) -> Entries:
    """The entries of the named protocol (the paper's setting as the earlier sessions ran it:
    what docs/results.md reproduces the paper with), keyed without their ``-named`` suffix; the
    privileged ceilings and the oracle, named by definition, keep their names."""
    from xdio_bench.evaluation.anonymity import settings_protocol

    return {
        name.removesuffix("-named"): e
        for name, e in entries.items()
        if settings_protocol(e["config"]["settings"]) == "named"
    }


def leaderboard_table(board: Path) -> str:
    """leaderboard/README.md as the board renders it (``board``: ``leaderboard/results``)."""
    from xdio_bench.leaderboard import collect, render_markdown

    return render_markdown(collect(Path(board).parent))


def _entry(entries: Entries, name: str) -> dict[str, Any] | None:
    """An entry; self-demo's main row joins its reacher (K = 200) and locomotion entries."""
    if name == "self-demo":
        parts = [entries[n] for n in ("self-demo-k200", "self-demo-locomotion") if n in entries]
        return {"summary": {k: v for p in parts for k, v in p["summary"].items()}} if parts else None
    return entries.get(name)


def cell(entry: dict[str, Any] | None, task: str, what: str = "score") -> str:
    from xdio_bench.tasks import get_task

    if entry is None:
        return "—"
    row = entry["summary"].get(get_task(task).env_id)
    if row is None:
        return "—"
    if "mean" not in row:
        return "n/a"
    if what == "score":
        return f"{row['mean']:.3f} ± {row['std']:.3f} (n={row['n_seeds']})"
    if what == "iqm":
        return f"{row['iqm']:.3f} [{row['iqm_ci_low']:.3f}, {row['iqm_ci_high']:.3f}]"
    if what == "success":
        return f"{row['success_rate']:.0%}"
    if what == "progress":
        return f"{row['progress']:.0%}" if row.get("progress") is not None else "—"
    if what == "map":
        return f"{100 * row['map_error']:.2f}" if row.get("map_error") is not None else "—"
    if what == "fit":
        return f"{row['fit_seconds']:.1f}"
    raise ValueError(what)


def table(
    title: str, rows: list[tuple[str, dict[str, Any] | None]], what: str, paper: bool = False, tasks: list[str] = TASKS
) -> str:
    """One table of docs/results.md: an entry a row, a task a column; ``paper`` adds the paper's
    number under each of its methods (on a v1 task: its number on the v0 task of that name)."""
    from xdio_bench.tasks import get_task

    out = [f"### {title}", "", "| entry | " + " | ".join(tasks) + " |", "|---|" + "---|" * len(tasks)]
    for name, entry in rows:
        out.append(f"| {name} | " + " | ".join(cell(entry, t, what) for t in tasks) + " |")
        if paper and name in PAPER:
            versions = [get_task(t) for t in tasks]
            values = [PAPER[name][TASKS.index(v.name)] for v in versions]  # the paper ran v0 only
            label = f"{name} (paper, on v0)" if any(v.version for v in versions) else f"{name} (paper)"
            out.append(f"| {label} | " + " | ".join(f"{v:.2f}" for v in values) + " |")
    return "\n".join(out) + "\n"


def sweep_times(entries: Entries) -> str:
    """Wall time of every run of every entry (each run's total_seconds: data, fit, BCO,
    evaluation), summed per file: what the sweeps cost on the machine that ran them."""
    out = [
        "### Sweep time (sum of the runs' wall time per results file)",
        "",
        "| results file | runs | hours | mean minutes per run |",
        "|---|---|---|---|",
    ]
    total = 0.0
    for name in sorted(entries, key=lambda n: f"{n}.json"):
        runs = [r for r in entries[name]["runs"] if r.get("total_seconds")]
        seconds = sum(r["total_seconds"] for r in runs)
        total += seconds
        if runs:
            out.append(f"| {name}.json | {len(runs)} | {seconds / 3600:.2f} | {seconds / 60 / len(runs):.1f} |")
    out.append(f"| all | | {total / 3600:.2f} | |")
    return "\n".join(out) + "\n"


def settings_table(entries: Entries, task: str, methods: list[str]) -> str:
    """Score on ``task`` vs inference demos K and proxy tasks M (the two figures' numbers); the
    full setting (K = 200, M = 4) is the method's main entry."""
    columns = [
        ("K=5", "-k5"),
        ("K=20", "-k20"),
        ("K=200", ""),
        ("M=1", "-m1"),
        ("M=2", "-m2"),
        ("M=3", "-m3"),
        ("M=4", ""),
    ]
    out = [
        f"### {task}: score vs inference demos K and proxy tasks M",
        "",
        "| entry | " + " | ".join(c for c, _ in columns) + " |",
        "|---|" + "---|" * len(columns),
    ]
    for method in methods:
        cells = []
        for _, suffix in columns:
            name = method + suffix if suffix or method != "self-demo" else "self-demo-k200"
            cells.append(cell(_entry(entries, name), task))
        out.append(f"| {method} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def results_tables(entries: Entries) -> str:
    """The generated middle of docs/results.md (each table followed by a blank line)."""
    from xdio_bench.tasks import get_task

    rows = [(n, _entry(entries, n)) for n in MAIN_ENTRIES]
    rows = [(n, e) for n, e in rows if e is not None]
    demos = [(f"self-demo K={k}", entries.get(f"self-demo-k{k}")) for k in (200, 20, 5)]
    demos = [d for d in demos if d[1]]
    v1 = [(n, _entry(entries, n)) for n in V1_ENTRIES]
    v1 = [(n, e) for n, e in v1 if e is not None and any(get_task(t).env_id in e["summary"] for t in V1_TASKS)]
    parts = [
        table("Normalised score, mean ± std over seeds", rows, "score", paper=True),
        table("IQM [95 % stratified bootstrap CI]", rows, "iqm"),
        table("Success rate", rows, "success"),
        table("Map error (cm; fingertip for the arms, torso for the ants)", rows, "map"),
        table("Fit time per task-seed (s)", rows, "fit"),
        sweep_times(entries),
        settings_table(entries, "M-R2R", ["self-demo", "xdio", "cca", "if"]),
        table("self-demo vs number of inference demos K", demos, "score"),
        table("self-demo success vs K", demos, "success"),
        table("v1 legged tasks: normalised score, mean ± std over seeds", v1, "score", paper=True, tasks=V1_TASKS),
        table("v1 legged tasks: success rate", v1, "success", tasks=V1_TASKS),
        table("v1 legged tasks: fraction of the route closed", v1, "progress", tasks=V1_TASKS),
    ]
    return "".join(p + "\n" for p in parts)


def results_doc(checked: Board, docs: Path) -> str:
    """docs/results.md: the intro, a blank line, the tables, the dials, the analysis."""
    entries = named_track(board_entries(checked))
    docs = Path(docs)
    return (
        (docs / "results_intro.md").read_text()
        + "\n"
        + results_tables(entries)
        + dials_section(checked)
        + (docs / "results_analysis.md").read_text()
    )


def curves(
    entries: Entries, letter: str, full_value: int
) -> dict[tuple[str, str], list[tuple[int, float, float, int]]]:
    """(method, task) -> [(K or M, mean, std, seeds)] from the entries that vary that setting
    (``<method>-k<K>``, ``<method>-m<M>``; the full setting is the method's main entry). Each
    curve uses only the seeds every one of its points holds."""
    scores: dict[tuple[str, str], dict[int, dict[int, float]]] = {}
    for name in sorted(entries, key=lambda n: f"{n}.json"):
        m = re.fullmatch(rf"(.+)-{letter}(\d+)", name)
        method, value = (m.group(1), int(m.group(2))) if m else (name, full_value)
        settings = entries[name]["config"]["settings"]
        if m is None and settings.get("num_demos" if letter == "k" else "num_proxy") not in (None, full_value):
            continue
        for run in entries[name]["runs"]:
            if run["status"] == "ok" and run.get("score") is not None:
                key = (method, run["task"].split("/")[1])
                scores.setdefault(key, {}).setdefault(value, {})[run["seed"]] = run["score"]
    points: dict[tuple[str, str], list[tuple[int, float, float, int]]] = {}
    for key, by_value in scores.items():
        common = set.intersection(*(set(s) for s in by_value.values()))
        if len(by_value) > 1 and common:
            points[key] = sorted(
                (value, float(np.mean([s[i] for i in common])), float(np.std([s[i] for i in common])), len(common))
                for value, s in by_value.items()
            )
    return points


def _self_demo_score(entries: Entries, task: str) -> float | None:
    for name in ("self-demo-k200", "self-demo-locomotion"):
        if name in entries:
            row = entries[name]["summary"].get(f"xDIO/{task}")
            if row and "mean" in row:
                return row["mean"]
    return None


FIGURES = (
    ("k", 200, "inference demos K", "score_vs_num_demos.png"),
    ("m", 4, "proxy tasks M", "score_vs_num_proxy.png"),
)


def plot(entries: Entries, letter: str, full_value: int, xlabel: str, path: Path) -> Path | None:
    """One of the paper's figures (matplotlib, Agg) into ``path``; None without data."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    entries = named_track(entries)
    data = curves(entries, letter, full_value)
    if not data:
        return None
    tasks = sorted({t for _, t in data})
    fig, axes = plt.subplots(1, len(tasks), figsize=(4 * len(tasks), 3.2), squeeze=False)
    for ax, task in zip(axes[0], tasks):
        for (method, t), pts in sorted(data.items()):
            if t != task:
                continue
            x, y, e, n = zip(*pts)
            ax.errorbar(x, y, yerr=e, marker="o", capsize=3, label=f"{method} (seeds: {n[0]})")
        lowest = min(y - e for pts in (v for (m, t), v in data.items() if t == task) for _, y, e, _ in pts)
        ax.set_ylim(min(-0.1, lowest - 0.05), 1.1)  # the 0 (random) to 1 (expert) scale, always
        ax.set_xscale("log" if letter == "k" else "linear")  # before the ticks: it resets them
        if letter == "m":
            # self-demo uses no proxy data, so M does not change it: drawn as a line, not a curve
            oracle = _self_demo_score(entries, task)
            if oracle is not None:
                ax.axhline(oracle, color="black", ls="--", lw=1, label="self-demo")
            ax.set_xticks(range(1, full_value + 1))
        ax.set_title(task)
        ax.set_xlabel(xlabel)
        ax.axhline(1.0, color="grey", lw=0.5)
        ax.set_ylabel("normalised score")
        ax.legend(fontsize=7)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def write_report(board: Path, docs: Path, leaderboard_readme: Path | None, figures: bool = True) -> list[Path]:
    """Rewrite docs/results.md, the figures and the leaderboard table from the entries."""
    from xdio_bench._io import atomic_write_bytes

    checked = checked_board(board)
    entries = board_entries(checked)
    written = [Path(docs) / "results.md"]
    atomic_write_bytes(written[0], results_doc(checked, docs).encode())
    if figures:
        for letter, full, label, name in FIGURES:
            if (p := plot(entries, letter, full, label, Path(docs) / "figures" / name)) is not None:
                written.append(p)
        written += dial_figures(checked, Path(docs))
    if leaderboard_readme is not None:
        atomic_write_bytes(leaderboard_readme, leaderboard_table(board).encode())
        written.append(leaderboard_readme)
    return written


def dial_figures(checked: Board, docs: Path) -> list[Path]:
    """Every dial's figure (the web board's, ranked track) under docs/figures/."""
    from xdio_bench._io import atomic_write_bytes
    from xdio_bench.leaderboard.dials import dial_tables
    from xdio_bench.leaderboard.site import dial_figure

    written = []
    for name, table in dial_tables(checked).items():
        if (svg := dial_figure(table)) is not None:
            path = Path(docs) / dial_figure_path(name)
            path.parent.mkdir(parents=True, exist_ok=True)
            atomic_write_bytes(path, svg)
            written.append(path)
    return written


def paired_difference(
    a: dict[int, float], b: dict[int, float], n_resamples: int = 10_000, seed: int = 0
) -> dict[str, float]:
    """Mean per-seed difference A − B over the seeds both hold (same seed: same demos, same
    inverse models), its 95 % bootstrap interval over seeds, and on how many seeds A wins."""
    from xdio_bench.evaluation.stats import stratified_bootstrap_ci

    seeds = sorted(set(a) & set(b))
    if not seeds:
        raise ValueError("the two entries share no seed on this task")
    diff = np.array([a[s] - b[s] for s in seeds])
    lo, hi = stratified_bootstrap_ci(diff, np.mean, n_resamples, seed=seed)
    return {
        "n_seeds": len(seeds),
        "mean": float(diff.mean()),
        "ci_low": float(lo),
        "ci_high": float(hi),
        "wins": int((diff > 0).sum()),
    }


def per_seed_scores(board: Path, entry: str, task: str) -> dict[int, float]:
    """Seed -> score of an entry's finished runs on a task (``M-R2R``)."""
    from xdio_bench.evaluation.results import load_results
    from xdio_bench.tasks import get_task

    path = Path(board) / f"{entry}.json"
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such leaderboard entry")
    task_id = get_task(task).env_id
    return {r["seed"]: r["score"] for r in load_results(path)["runs"] if r["task"] == task_id and r["status"] == "ok"}
