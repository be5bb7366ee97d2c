"""The board: a folder of entries (``results/<name>.json`` + ``cards/<name>.yaml``), how an entry
gets in (``submit``), and the Markdown table generated from them (``leaderboard/README.md``).

Every figure shown is recomputed from the runs (:mod:`xdio_bench.leaderboard.validate`); no
``summary`` field of a results file is ever displayed. One bad entry does not take the board down:
it is listed under "invalid entries" with its one-line reason.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from xdio_bench._io import atomic_write_bytes
from xdio_bench.leaderboard.schema import EntryError, check_name, parse_card
from xdio_bench.leaderboard.validate import MIN_SEEDS, Entry, validate
from xdio_bench.tasks import TASKS

RESULTS_DIR, CARDS_DIR = "results", "cards"
# Where a no-learning reference scores within this much of self-demo, the task does not test
# correspondence learning (docs/specification.md §6), and the table says so beside it.
TRIVIAL_MARGIN = 0.05
# The references that learn nothing (xdio_bench/references.py).
NO_LEARNING_REFERENCES = ("identity", "moment-matching", "shared-parts")
# A task tests correspondence learning where the best state map (the ceiling) beats every map
# that learns nothing by at least this much.
HEADROOM_MARGIN = 0.3
CEILING_REFERENCE = "ground-truth"


@dataclass
class Board:
    """Every valid entry by name, and every invalid one with its reason."""

    entries: dict[str, Entry] = field(default_factory=dict)
    invalid: dict[str, str] = field(default_factory=dict)

    @property
    def main(self) -> dict[str, Entry]:
        """Default-setting entries that are not oracles: the ranked table."""
        return {n: e for n, e in self.entries.items() if e.default_setting and not e.oracle}

    @property
    def oracles(self) -> dict[str, Entry]:
        return {n: e for n, e in self.entries.items() if e.oracle}

    @property
    def other(self) -> dict[str, Entry]:
        return {n: e for n, e in self.entries.items() if not e.default_setting and not e.oracle}


def task_ids() -> list[str]:
    """Every task of the benchmark, in TASKS order (new tasks appear without code changes)."""
    return [t.env_id for t in TASKS.values()]


def paths(root: Path, name: str) -> tuple[Path, Path]:
    """Results file and card of entry ``name`` under the board ``root``."""
    check_name(name)
    return root / RESULTS_DIR / f"{name}.json", root / CARDS_DIR / f"{name}.yaml"


def load_entry(root: Path, name: str) -> Entry:
    results, card = paths(root, name)
    entry = validate(results, card if card.exists() else None, name)
    if entry.card is None:
        raise EntryError(f"{card}: the entry {name!r} has no method card")
    return entry


def collect(root: Path) -> Board:
    """Validate every entry under ``root``; a bad entry is listed as invalid, not fatal."""
    board = Board()
    for path in sorted((Path(root) / RESULTS_DIR).glob("*.json")):
        try:
            board.entries[path.stem] = load_entry(Path(root), path.stem)
        except EntryError as e:
            board.invalid[path.stem] = str(e)
    return board


@dataclass
class Submitted:
    target: Path
    card: Path
    replaced: str | None  # what the entry replaced, in words


def submit(results_file: Path, root: Path, card_file: Path | None = None, name: str | None = None,
           replace: bool = False) -> Submitted:
    """Validate ``results_file`` with its card and copy both onto the board under ``name``
    (default: the card's name). An existing entry of that name is replaced only with
    ``replace``, and the outcome says what it was."""
    results_file, root = Path(results_file), Path(root)
    if card_file is None:
        if name is None:
            raise EntryError("no method card: pass --card CARD.yaml (leaderboard/SCHEMA.md)")
        card_file = paths(root, name)[1]
        if not card_file.exists():
            raise EntryError(f"no method card for {name!r} on the board: pass --card CARD.yaml")
    card = parse_card(Path(card_file))
    name = check_name(card.name if name is None else name)
    target, card_target = paths(root, name)
    entry = validate(results_file, card_file, name)
    replaced = None
    if target.exists() or card_target.exists():
        if not replace:
            held = target if target.exists() else card_target
            raise EntryError(f"{held}: an entry named {name!r} exists; pass --replace to replace it")
        try:
            old = validate(target, None, name)
            replaced = (f"{name}: {old.method}, {len(old.results['runs'])} runs, created "
                        f"{old.results.get('created', '?')}")
        except EntryError as e:
            replaced = f"{name}: an invalid entry ({e})"
    for path in (target, card_target):
        if path.resolve().parent != (root / path.parent.name).resolve():
            raise EntryError(f"{path}: outside the board {root}")  # cannot happen for a slug; belt and braces
    atomic_write_bytes(target, results_file.read_bytes())
    atomic_write_bytes(card_target, Path(card_file).read_bytes())
    del entry
    return Submitted(target, card_target, replaced)


# --- the Markdown table ---------------------------------------------------------------------

def trivial_tasks(board: Board) -> dict[str, str]:
    """Tasks where a no-learning reference comes within TRIVIAL_MARGIN of self-demo (the oracle
    with every demo), computed from the recomputed means."""
    top: dict[str, float] = {}
    for e in board.oracles.values():
        if e.default_setting and e.method == "self-demo":
            for task, row in e.summary.items():
                if "mean" in row:
                    top[task] = row["mean"]
    out = {}
    for e in board.entries.values():
        if e.method not in NO_LEARNING_REFERENCES or not e.default_setting:
            continue
        for task, row in e.summary.items():
            if "mean" in row and task in top and row["mean"] >= top[task] - TRIVIAL_MARGIN:
                out[task] = e.method
    return out


def headroom(board: Board) -> dict[str, dict[str, Any]]:
    """Per task: the floor (``random``), the best learning-free reference that applies (the
    no-learning references and ``random``), the ceiling (``ground-truth``, the best state map,
    where the task has one; else self-demo, an upper bound on it), and whether the ceiling
    clears the best learning-free map by HEADROOM_MARGIN. Recomputed means, default settings."""
    def means(method: str, pool: dict[str, Entry]) -> dict[str, float]:
        out: dict[str, float] = {}
        for e in pool.values():
            if e.method == method and e.default_setting:
                out.update({t: row["mean"] for t, row in e.summary.items() if "mean" in row})
        return out

    everyone = board.entries
    free = {m: means(m, everyone) for m in (*NO_LEARNING_REFERENCES, "random")}
    floor, ceiling, self_demo = free["random"], means(CEILING_REFERENCE, everyone), means("self-demo", everyone)
    rows = {}
    for task in task_ids():
        scored = {m: v[task] for m, v in free.items() if task in v}
        top = ceiling.get(task, self_demo.get(task))
        if not scored or top is None:
            continue
        best = max(scored, key=scored.get)
        rows[task] = {"floor": floor.get(task), "best_no_learning": best, "best_no_learning_score": scored[best],
                      "ceiling": top, "ceiling_from": CEILING_REFERENCE if task in ceiling else "self-demo",
                      "self_demo": self_demo.get(task), "headroom": top - scored[best],
                      # without a ceiling, self-demo only bounds it: the verdict stays open
                      "tests_correspondence": (top - scored[best] >= HEADROOM_MARGIN) if task in ceiling else None}
    return rows


def cell_text(entry: Entry, task: str) -> str:
    row = entry.summary.get(task)
    if row is None:
        return ""
    if "mean" not in row:
        return "n/a"
    text = (f"{row['iqm']:.2f} [{row['iqm_ci_low']:.2f}, {row['iqm_ci_high']:.2f}] "
            f"({row['success_rate']:.0%}, n={row['n_seeds']})")
    if row.get("map_error") is not None:
        text += f", {100 * row['map_error']:.1f} cm"
    if entry.default_setting and not entry.oracle and entry.rank_status(task) is not None:
        text += " ‡"
    return text


def _table(entries: dict[str, Entry], trivial: dict[str, str], label: bool) -> list[str]:
    tasks = task_ids()
    lines = ["| entry | track | " + " | ".join(t.split("/")[1] + (" †" if t in trivial else "") for t in tasks) + " |",
             "|---|---|" + "---|" * len(tasks)]
    for name, e in entries.items():
        title = f"{name} ({e.variation})" if label and e.variation else name
        lines.append(f"| {title} | {e.track} | " + " | ".join(cell_text(e, t) for t in tasks) + " |")
    return lines


def render_markdown(board: Board) -> str:
    """leaderboard/README.md: the ranked table, the oracles, the other settings, invalid entries."""
    trivial = trivial_tasks(board)
    lines = ["# Leaderboard", "",
             "Generated by `xdio-bench leaderboard --out leaderboard/README.md` from the entries in "
             "`results/` and `cards/`; every figure is recomputed from the per-episode returns "
             "(`leaderboard/SCHEMA.md`). The web version: `xdio-bench leaderboard --html DIR`.", ""]
    lines += _table(board.main, trivial, label=False)
    lines += ["",
              "Cells: IQM of the normalised score over (seed, inference task) with its 95 % stratified "
              "bootstrap interval (success rate, number of seeds), and the map's ground-truth error where "
              "one exists (fingertip for the arms, torso for the ants). Track: `zero-shot` methods use "
              "the proxy tasks only, `adapted` ones also the expert's inference-task states (method card).",
              f"‡ shown, not ranked: a ranked cell needs seeds 0..N-1 with N ≥ {MIN_SEEDS} and no failed run "
              "(M-A2A's entries have 8 seeds so far)."]
    for task, method in sorted(trivial.items()):
        lines.append(f"† {task.split('/')[1]}: `{method}` (no learning) scores within {TRIVIAL_MARGIN} of "
                     "self-demo — this task does not test correspondence learning.")
    room = headroom(board)
    if room:
        def num(x: float | None) -> str:
            return "—" if x is None else f"{x:.2f}"

        lines += ["", f"Headroom (mean scores): a task tests correspondence learning where its ceiling beats "
                  f"the best learning-free map by ≥ {HEADROOM_MARGIN}. Ceiling: `{CEILING_REFERENCE}` "
                  "(the exact state map, privileged) where the task has one, else self-demo (an upper bound).", "",
                  "| task | floor (random) | best learning-free | ceiling | self-demo | headroom | tests correspondence |",
                  "|---|---|---|---|---|---|---|"]
        for task, r in room.items():
            lines.append(f"| {task.split('/')[1]} | {num(r['floor'])} | `{r['best_no_learning']}` "
                         f"{r['best_no_learning_score']:.2f} | {r['ceiling']:.2f} ({r['ceiling_from']}) | "
                         f"{num(r['self_demo'])} | {round(r['headroom'], 2) + 0.0:.2f} | "
                         f"{ {True: 'yes', False: 'no', None: 'no ceiling yet'}[r['tests_correspondence']]} |")
    if board.oracles:
        lines += ["", "Oracles and ceilings (handed the agent's hidden demos, or reading both domains' physics; never ranked):", ""]
        lines += _table(board.oracles, {}, label=True)
    if board.other:
        lines += ["", "Other settings (the figures' variations of K and M; not ranked with the table above):", ""]
        lines += _table(board.other, {}, label=True)
    if board.invalid:
        lines += ["", "Invalid entries (not shown):", ""]
        lines += [f"* `{name}`: {reason}" for name, reason in sorted(board.invalid.items())]
    return "\n".join(lines) + "\n"


def table_rows(board: Board) -> list[dict[str, Any]]:
    """One row per (entry, task) with a scored run: the CSV/JSON download of the web board."""
    rows = []
    for name, e in board.entries.items():
        for task in task_ids():
            row = e.summary.get(task)
            if not row or "mean" not in row:
                continue
            rows.append({"entry": name, "method": e.method, "track": e.track,
                         "setting": e.variation or "default", "task": task,
                         "iqm": row["iqm"], "iqm_ci_low": row["iqm_ci_low"], "iqm_ci_high": row["iqm_ci_high"],
                         "mean": row["mean"], "std": row["std"], "success_rate": row["success_rate"],
                         "map_error_m": row["map_error"], "n_seeds": row["n_seeds"], "n_failed": row["n_failed"],
                         "ranked": e.rank_status(task) is None, "not_ranked_because": e.rank_status(task) or ""})
    return rows
