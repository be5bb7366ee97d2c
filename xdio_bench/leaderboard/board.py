"""The board: a folder of entries (``results/<name>.json`` + ``cards/<name>.yaml``), read and
validated into a :class:`Board`, which says which of its cells each track ranks.

Every figure shown is recomputed from the runs (:mod:`xdio_bench.leaderboard.validate`); no
``summary`` field of a results file is ever displayed. One bad entry does not take the board down:
it is listed under "invalid entries" with its one-line reason. Getting in: :mod:`.submit`; the
rule of what is ranked: :mod:`.headroom`; the Markdown: :mod:`.markdown`; tolerance profiles:
:mod:`.tolerance`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from xdio_bench.leaderboard.headroom import (
    HEADROOM_MARGIN,
    NOT_TESTING,
    RANKED_PROTOCOL,
    HeadroomRow,
    headroom_rows,
    untested_reasons,
)
from xdio_bench.leaderboard.schema import EntryError, check_name
from xdio_bench.leaderboard.validate import MIN_SEEDS, Entry, validate
from xdio_bench.tasks import board_tasks

RESULTS_DIR, CARDS_DIR = "results", "cards"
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
    # headroom(protocol), computed once per protocol: every cell asks for its task's verdict
    _headroom: dict[str, dict[str, HeadroomRow]] = field(default_factory=dict, init=False, repr=False, compare=False)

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

    def headroom(self, protocol: str = RANKED_PROTOCOL) -> dict[str, HeadroomRow]:
        """The headroom rule's rows of the board's tasks in ``protocol``'s track (:mod:`.headroom`)."""
        if protocol not in self._headroom:
            self._headroom[protocol] = headroom_rows(self.entries.values(), protocol, task_ids())
        return self._headroom[protocol]

    def verdicts(self, protocol: str = RANKED_PROTOCOL) -> dict[str, bool | None]:
        """Per task with a headroom row: does it test correspondence in ``protocol``'s track
        (None: no ceiling yet)."""
        return {task: row.tests_correspondence for task, row in self.headroom(protocol).items()}

    def untested(self, entry: Entry, task: str) -> bool:
        """Is (entry, task) a scored cell in a column its track marks † (the task does not test
        correspondence in the entry's protocol)? Oracles are ranked in no track."""
        scored = "mean" in entry.summary.get(task, {})
        row = self.headroom(entry.protocol).get(task)
        verdict = None if row is None else row.tests_correspondence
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


def headroom(board: Board, protocol: str = RANKED_PROTOCOL) -> dict[str, HeadroomRow]:
    """The headroom rule's rows of ``board``'s tasks in ``protocol``'s track (:mod:`.headroom`)."""
    return board.headroom(protocol)


def untested_tasks(board: Board, protocol: str = RANKED_PROTOCOL) -> dict[str, str]:
    """Tasks the headroom rule says do not test correspondence in ``protocol``'s track (marked
    †, never ranked there), with the reason in words."""
    return untested_reasons(board.headroom(protocol))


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
