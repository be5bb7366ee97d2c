"""The leaderboard: entries that the benchmark itself vouches for, and the pages made of them.

An entry is a results file written by ``xdio-bench eval`` plus a method card
(``leaderboard/results/<name>.json``, ``leaderboard/cards/<name>.yaml``). Nothing in it is trusted:
:mod:`.validate` recomputes every score from the per-episode returns and the package's pinned
reference returns; :mod:`.rerun` re-runs sampled runs from the entry's ``method_spec``;
:mod:`.board` renders the Markdown table and :mod:`.site` the static web board.
"""

from xdio_bench.leaderboard.board import (
    NO_LEARNING_REFERENCES,
    TRIVIAL_MARGIN,
    Board,
    Submitted,
    collect,
    load_entry,
    paths,
    render_markdown,
    submit,
    table_rows,
    task_ids,
    trivial_tasks,
)
from xdio_bench.leaderboard.schema import MAX_ENTRY_BYTES, Card, EntryError, check_name
from xdio_bench.leaderboard.validate import MIN_SEEDS, Entry, validate

__all__ = ["Board", "Card", "Entry", "EntryError", "MAX_ENTRY_BYTES", "MIN_SEEDS", "NO_LEARNING_REFERENCES",
           "Submitted", "TRIVIAL_MARGIN", "check_name", "collect", "load_entry", "paths", "render_markdown",
           "submit", "table_rows", "task_ids", "trivial_tasks", "validate"]
