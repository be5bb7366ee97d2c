"""The leaderboard: entries that the benchmark itself vouches for, and the pages made of them.

An entry is a results file written by ``xdio-bench eval`` plus a method card
(``leaderboard/results/<name>.json``, ``leaderboard/cards/<name>.yaml``). Nothing in it is trusted:
:mod:`.validate` recomputes every score from the per-episode returns and the package's pinned
reference returns; :mod:`.rerun` re-runs sampled runs from the entry's ``method_spec``;
:mod:`.board` reads a board, :mod:`.submit` adds to it, :mod:`.headroom` says what it ranks,
:mod:`.markdown` renders the Markdown table and :mod:`.site` the static web board.
"""

from xdio_bench.leaderboard.board import Board, collect, headroom, load_entry, paths, task_ids, untested_tasks
from xdio_bench.leaderboard.copies import shared_runs, shared_with
from xdio_bench.leaderboard.headroom import HEADROOM_MARGIN, NO_LEARNING_REFERENCES, HeadroomRow
from xdio_bench.leaderboard.markdown import render_markdown, table_rows
from xdio_bench.leaderboard.schema import MAX_ENTRY_BYTES, Card, EntryError, check_name
from xdio_bench.leaderboard.submit import Submitted, submit
from xdio_bench.leaderboard.validate import MIN_SEEDS, Entry, validate

__all__ = [
    "HEADROOM_MARGIN",
    "MAX_ENTRY_BYTES",
    "MIN_SEEDS",
    "NO_LEARNING_REFERENCES",
    "Board",
    "Card",
    "Entry",
    "EntryError",
    "HeadroomRow",
    "Submitted",
    "check_name",
    "collect",
    "headroom",
    "load_entry",
    "paths",
    "render_markdown",
    "shared_runs",
    "shared_with",
    "submit",
    "table_rows",
    "task_ids",
    "untested_tasks",
    "validate",
]
