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

from xdio_bench import entries
from xdio_bench._io import atomic_write_bytes
from xdio_bench.leaderboard.copies import shared_with
from xdio_bench.leaderboard.schema import EntryError, check_name, parse_card
from xdio_bench.leaderboard.validate import MIN_SEEDS, Entry, tasks_by_id, validate
from xdio_bench.tasks import board_tasks

RESULTS_DIR, CARDS_DIR = "results", "cards"
RANKED_PROTOCOL = "anonymous"
# Per protocol, the entries that learn nothing (xdio_bench/entries.py), ``random`` (the floor)
# among them: in the anonymous protocol what a method can build without names (identity and
# moment-matching act on the shuffled columns there); in the named one also the maps that read
# state names, the documented meaning of each dimension and the task id.
LEARNING_FREE = entries.LEARNING_FREE
NO_LEARNING_REFERENCES = tuple(m for m in LEARNING_FREE["named"] if m != "random")
# The paper's four methods: a task where every one of them has an entry within SATURATION of
# its ceiling is marked saturated in that track (it no longer separates them).
PAPER_METHODS = entries.PAPER_METHODS
SATURATION = 0.05
# The one rule of what the board ranks (leaderboard/SCHEMA.md):
# a task tests correspondence learning where the best state map (the ceiling) beats every map
# that learns nothing by at least this much. A task that does not is shown, never ranked.
HEADROOM_MARGIN = 0.3
CEILING_REFERENCE = entries.CEILING
RANDOM_POLICY = "random policy"  # the normalised score's 0: no map, no imitation
NOT_TESTING = "the task does not test correspondence (headroom < {margin})"
# One mark per reason a cell is shown but not ranked, each with its legend (printed once): †
# marks a task's column in a track it does not test correspondence in, and that column's cells
# carry no other mark; a cell of another column, one mark per reason of its own (by the kinds of
# Entry.unranked_reasons). The oracle and other-settings tables say in their titles why they
# are not ranked.
UNTESTED_MARK = "†"
UNTESTED_LEGEND = (
    "on a task's column: the task does not test correspondence learning in that track "
    "(the headroom rule; the numbers under the track's table), so none of its cells is ranked "
    "there, and they carry no other mark"
)
MARKS = {
    "seeds": ("‡", f"on a cell: not ranked, its seeds are not 0..N-1 with N ≥ {MIN_SEEDS}"),
    "failed": ("¶", "on a cell: not ranked, a run of it failed (its results file and web page give the error)"),
}


@dataclass
class Board:
    """Every valid entry by name, and every invalid one with its reason."""

    entries: dict[str, Entry] = field(default_factory=dict)
    invalid: dict[str, str] = field(default_factory=dict)
    root: Path | None = None  # the folder it was collected from (its tolerance profiles)
    # headroom(self, protocol), computed once per protocol: every cell asks for its task's verdict
    _headroom: dict[str, dict[str, dict[str, Any]]] = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def main(self) -> dict[str, Entry]:
        """Default-setting entries of the anonymous protocol that are not oracles: the ranked table."""
        return self.track(RANKED_PROTOCOL)

    @property
    def named(self) -> dict[str, Entry]:
        """Default-setting entries of the named protocol: the named track, ranked apart."""
        return self.track("named")

    def track(self, protocol: str) -> dict[str, Entry]:
        return {n: e for n, e in self.entries.items() if e.default_setting and not e.oracle and e.protocol == protocol}

    @property
    def oracles(self) -> dict[str, Entry]:
        return {n: e for n, e in self.entries.items() if e.oracle}

    @property
    def other(self) -> dict[str, Entry]:
        return {n: e for n, e in self.entries.items() if not e.default_setting and not e.oracle}

    def verdicts(self, protocol: str = RANKED_PROTOCOL) -> dict[str, bool | None]:
        """Per task with a headroom row: does it test correspondence in ``protocol``'s track
        (None: no ceiling yet)."""
        return {task: row["tests_correspondence"] for task, row in headroom(self, protocol).items()}

    def untested(self, entry: Entry, task: str) -> bool:
        """Is (entry, task) a scored cell in a column its track marks † (the task does not test
        correspondence in the entry's protocol)? Oracles are ranked in no track."""
        scored = "mean" in entry.summary.get(task, {})
        verdict = headroom(self, entry.protocol).get(task, {}).get("tests_correspondence")
        return scored and not entry.oracle and verdict is False

    def unranked_reasons(self, entry: Entry, task: str) -> dict[str, str]:
        """Why the (entry, task) cell is not ranked in its track, by kind (empty: ranked): the
        task's headroom verdict (``untested``) alone where it holds, else the entry's own reasons
        (:meth:`Entry.unranked_reasons`)."""
        if self.untested(entry, task):
            return {"untested": NOT_TESTING.format(margin=HEADROOM_MARGIN)}
        return entry.unranked_reasons(task)

    def rank_status(self, entry: Entry, task: str) -> str | None:
        """None if the (entry, task) cell is ranked in its track, else why it is shown but not
        ranked (``; ``-joined): the task's headroom verdict in the entry's track comes first and
        alone, else the entry's own reasons (oracle, setting, failures, seeds)."""
        return "; ".join(self.unranked_reasons(entry, task).values()) or None

    def marks(self, entry: Entry, task: str) -> list[str]:
        """The cell's marks in its track's table: one per reason of its own (MARKS); none in a †
        column (the header's mark covers its cells), none for oracles and other settings."""
        reasons = self.unranked_reasons(entry, task)
        return [mark for kind, (mark, _) in MARKS.items() if kind in reasons]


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


def task_ids() -> list[str]:
    """Every task the board has a column for, in TASKS order (new tasks appear without code
    changes; a dial's own levels are shown by `xdio-bench dials`, not as columns)."""
    return [t.env_id for t in board_tasks()]


def paths(root: Path, name: str) -> tuple[Path, Path]:
    """Results file and card of entry ``name`` under the board ``root``."""
    check_name(name)
    return root / RESULTS_DIR / f"{name}.json", root / CARDS_DIR / f"{name}.yaml"


def refuse_symlink(path: Path) -> None:
    """A board's files and ``submit``'s arguments are read where they are: a symbolic link
    (which would bring in a file from outside the board, or a system file) is refused."""
    if Path(path).is_symlink():
        raise EntryError(f"{path}: a symbolic link; the board reads only plain files")


def load_entry(root: Path, name: str) -> Entry:
    results, card = paths(root, name)
    for path in (Path(root), Path(root) / RESULTS_DIR, Path(root) / CARDS_DIR, results, card):
        refuse_symlink(path)
    entry = validate(results, card if card.exists() else None, name)
    if entry.card is None:
        raise EntryError(f"{card}: the entry {name!r} has no method card")
    return entry


def collect(root: Path) -> Board:
    """Validate every entry under ``root``; a bad entry is listed as invalid, not fatal."""
    board = Board(root=Path(root))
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


def submit(
    results_file: Path, root: Path, card_file: Path | None = None, name: str | None = None, replace: bool = False
) -> Submitted:
    """Validate ``results_file`` with its card and copy both onto the board under ``name``
    (default: the card's name). An existing entry of that name is replaced only with
    ``replace``, and the outcome says what it was."""
    results_file, root = Path(results_file), Path(root)
    for given in (results_file, card_file):
        if given is not None:
            refuse_symlink(Path(given))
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
            replaced = (
                f"{name}: {old.method}, {len(old.results['runs'])} runs, created {old.results.get('created', '?')}"
            )
        except EntryError as e:
            replaced = f"{name}: an invalid entry ({e})"
    # One entry, one set of runs (leaderboard/copies.py): the entry it replaces aside, no other
    # entry may hold the same runs.
    shared = shared_with(entry, collect(root).entries, exclude=(name,))
    if shared:
        other, runs = next(iter(shared.items()))
        task, seed = runs[0]
        raise EntryError(
            f"{results_file}: {len(runs)} of its runs are the runs of the entry {other!r} "
            f"(first: {task} seed {seed}); one entry, one set of runs: resubmit that entry "
            f"with --name {other} --replace"
        )
    for path in (target, card_target):
        if path.resolve().parent != (root / path.parent.name).resolve():
            raise EntryError(f"{path}: outside the board {root}")  # cannot happen for a slug; belt and braces
    atomic_write_bytes(target, results_file.read_bytes())
    atomic_write_bytes(card_target, Path(card_file).read_bytes())
    del entry
    return Submitted(target, card_target, replaced)


# --- the Markdown table ---------------------------------------------------------------------


def headroom(board: Board, protocol: str = RANKED_PROTOCOL) -> dict[str, dict[str, Any]]:
    """Per task, in ``protocol``'s track: the floor (``random``), the best learning-free entry
    of that track (LEARNING_FREE, and the random policy, whose score is 0), the ceiling
    (``ground-truth``, the best state map, where the task has one; else self-demo, an upper
    bound on it), whether the ceiling clears the best learning-free map by HEADROOM_MARGIN, and
    whether every paper method present is within SATURATION of the ceiling. Recomputed means,
    default settings; computed once per board and protocol."""
    if protocol not in board._headroom:
        board._headroom[protocol] = _headroom_rows(board, protocol)
    return board._headroom[protocol]


def _headroom_rows(board: Board, protocol: str, tasks: list[str] | None = None) -> dict[str, dict[str, Any]]:
    """headroom's rows, for the board's tasks or for ``tasks`` (a dial's levels)."""

    def means(method: str, in_track: bool = True) -> dict[str, float]:
        out: dict[str, float] = {}
        for e in board.entries.values():
            if e.method == method and e.default_setting and (e.protocol == protocol or not in_track):
                out.update({t: row["mean"] for t, row in e.summary.items() if "mean" in row})
        return out

    free = {m: means(m) for m in LEARNING_FREE[protocol]}
    # the ceilings and the oracle are privileged: the same entries bound both tracks
    floor, ceiling, self_demo = free["random"], means(CEILING_REFERENCE, False), means("self-demo", False)
    paper = {m: means(m) for m in PAPER_METHODS}
    rows = {}
    for task in task_ids() if tasks is None else tasks:
        # The score's own zero is the uniform-random policy: learning-free, and on every task.
        scored = {RANDOM_POLICY: 0.0, **{m: v[task] for m, v in free.items() if task in v}}
        top = ceiling.get(task, self_demo.get(task))
        if top is None:
            continue
        best = max(scored, key=scored.get)
        methods = [v[task] for v in paper.values() if task in v]
        rows[task] = {
            "floor": floor.get(task),
            "best_no_learning": best,
            "best_no_learning_score": scored[best],
            "ceiling": top,
            "ceiling_from": CEILING_REFERENCE if task in ceiling else "self-demo",
            "self_demo": self_demo.get(task),
            "headroom": top - scored[best],
            # without a ceiling, self-demo only bounds it: the verdict stays open
            "tests_correspondence": (top - scored[best] >= HEADROOM_MARGIN) if task in ceiling else None,
            # only where the track ranks the task: near a ceiling that is itself near 0 is no feat
            "saturated": len(methods) == len(PAPER_METHODS)
            and task in ceiling
            and top - scored[best] >= HEADROOM_MARGIN
            and all(top - m <= SATURATION for m in methods),
        }
    return rows


def untested_tasks(board: Board, protocol: str = RANKED_PROTOCOL) -> dict[str, str]:
    """Tasks the headroom rule says do not test correspondence in ``protocol``'s track (marked
    †, never ranked there), with the reason in words."""
    return {
        task: (
            f"ceiling {r['ceiling']:.2f} ({r['ceiling_from']}) − `{r['best_no_learning']}` "
            f"{r['best_no_learning_score']:.2f} (learns nothing) = {round(r['headroom'], 2) + 0.0:.2f} "
            f"< {HEADROOM_MARGIN}"
        )
        for task, r in headroom(board, protocol).items()
        if r["tests_correspondence"] is False
    }


TOLERANCE_DIR = "tolerance"
UNRECORDED_PROFILE = (
    "° made before profiles recorded the datasets they read: the scores recompute from "
    "the returns, but which files gave them is not checked."
)


def tolerance(root: Path) -> tuple[dict[str, dict[str, Any]], dict[str, str]]:
    """The tolerance profiles under ``root/tolerance`` (``xdio-bench diagnose``): per task, each
    distortion's score (recomputed from its returns and the package's references), success and
    progress; and the files that are not valid profiles, with the reason."""
    from pydantic import ValidationError

    from xdio_bench._io import read_json
    from xdio_bench.evaluation.diagnose import profile_rows
    from xdio_bench.leaderboard.schema import Profile, one_line

    found: dict[str, dict[str, Any]] = {}
    invalid: dict[str, str] = {}
    for path in sorted((Path(root) / TOLERANCE_DIR).glob("*.json")):
        try:
            refuse_symlink(path)
            profile = _checked_profile(Profile.model_validate(read_json(path, strict=True)), path)
        except ValidationError as e:  # one line naming the field, as for an entry
            invalid[path.name] = one_line(path, e)
            continue
        except (ValueError, OSError) as e:
            invalid[path.name] = str(e).splitlines()[0]
            continue
        found[path.stem] = {
            "task": profile["task"],
            "splits": profile["splits"],
            "alpha": profile["config"]["alpha_iterations"],
            "datasets_recorded": profile["dataset_hashes"] is not None,
            "rows": {r["distortion"]: r for r in profile_rows(profile)},
        }
    return found, invalid


def _checked_profile(profile: Any, path: Path) -> dict[str, Any]:
    """A parsed profile as a dict, after the checks past its shape (one-line ValueError): a
    profile that records its datasets must have read the files the package ships."""
    from xdio_bench.data.store import shipped_hashes
    from xdio_bench.evaluation.diagnose import check_distortion, profile_dataset_keys

    task = tasks_by_id().get(profile.task)
    if task is None:
        raise ValueError(f"{path}: task {profile.task!r} is not a task of this benchmark")
    if profile.dataset_hashes is not None:
        missing = sorted(profile_dataset_keys(task, profile.seed) - set(profile.dataset_hashes))
        if missing:
            raise ValueError(f"{path}: dataset_hashes lacks {missing[0]}, a file the profile reads")
        shipped = shipped_hashes()
        for key, digest in sorted(profile.dataset_hashes.items()):
            if shipped.get(key) != digest:
                raise ValueError(f"{path}: was made on a {key} that is not the one this benchmark ships (rerun it)")
    for name, rows in profile.distortions.items():
        check_distortion(name)
        for split, row in rows.items():
            if split not in profile.splits or split not in task.inference_splits:
                raise ValueError(f"{path}: distortions.{name}.{split}: not an inference split of the profile")
            if not len(row.returns) == len(row.successes) == len(row.progress):
                raise ValueError(
                    f"{path}: distortions.{name}.{split}: returns, successes and progress differ in length"
                )
    return profile.model_dump()


def _tolerance_lines(root: Path) -> list[str]:
    from xdio_bench.evaluation.diagnose import DISTORTIONS

    found, invalid = tolerance(root)
    if not found and not invalid:
        return []
    lines = [
        "",
        "Tolerance (`xdio-bench diagnose TASK`, docs/tolerance.md): self-demo through the same BCO "
        "step with its demos distorted, seed 0 — how exact a map must be on each task. The last two "
        "columns hand BCO no expert data, only the agent's own proxy demos (turned by the arena's "
        "symmetry onto the inference task): learning-free maps over whole trajectories. Score "
        "(success).",
        "",
        "| profile | splits | " + " | ".join(DISTORTIONS) + " |",
        "|---|---|" + "---|" * len(DISTORTIONS),
    ]
    for name, p in found.items():
        cells = [
            f"{p['rows'][d]['score']:.2f} ({p['rows'][d]['success_rate']:.0%})" if d in p["rows"] else ""
            for d in DISTORTIONS
        ]
        splits = "all" if len(p["splits"]) > 1 else p["splits"][0]
        lines.append(f"| {name}{'' if p['datasets_recorded'] else ' °'} | {splits} | " + " | ".join(cells) + " |")
    if not all(p["datasets_recorded"] for p in found.values()):
        lines += ["", UNRECORDED_PROFILE]
    lines += [f"* invalid profile `{n}`: {why}" for n, why in invalid.items()]
    return lines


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
    room = headroom(board, protocol)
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
        "(the best state map known, privileged: the exact map on the arms, a regression on hidden "
        "time-aligned pairs on the v0 legs, a lookup into hidden agent demos on the v1 legs); "
        "without one, self-demo only bounds it and the verdict stays open.",
        "",
        "| task | floor (random) | best learning-free | ceiling | self-demo | headroom | tests correspondence |",
        "|---|---|---|---|---|---|---|",
    ]
    for task, r in room.items():
        tested = verdict[r["tests_correspondence"]] + (", saturated" if r["saturated"] else "")
        lines.append(
            f"| {task.split('/')[1]} | {num(r['floor'])} | `{r['best_no_learning']}` "
            f"{r['best_no_learning_score']:.2f} | {r['ceiling']:.2f} ({r['ceiling_from']}) | "
            f"{num(r['self_demo'])} | {round(r['headroom'], 2) + 0.0:.2f} | {tested} |"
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
