"""What every ``xdio-bench`` command shares: the typer apps, the consoles, one-line user errors,
the results table. The commands themselves: :mod:`xdio_bench.cli` (the benchmark's) and
:mod:`xdio_bench.cli_experiments` (sweeps, the run store, the report).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from xdio_bench import entries

app = typer.Typer(
    help="xDIO benchmark: cross-domain imitation from observation.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
)
data_app = typer.Typer(help="The fixed datasets: verify or rebuild them.", no_args_is_help=True)
experts_app = typer.Typer(help="The per-domain experts: rebuild or evaluate them.", no_args_is_help=True)
app.add_typer(data_app, name="data")
app.add_typer(experts_app, name="experts")

console = Console()
err_console = Console(stderr=True)
F = TypeVar("F", bound=Callable)


class UserError(Exception):
    """A mistake in what the user asked for; reported in one line."""


def user_errors(fn: F) -> F:
    """Turn the errors a user can cause into one red line and exit code 2."""
    from xdio_bench.data.store import DatasetError

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except (UserError, ValueError, DatasetError, FileNotFoundError) as e:
            # the message may quote user input ("[a-z0-9]", a method's name): never read as markup
            err_console.print(f"[bold red]error:[/] {escape(str(e))}", highlight=False, soft_wrap=True)
            raise typer.Exit(2) from None

    return wrapper  # type: ignore[return-value]


METHOD_HELP = entries.METHODS_HELP
PROTOCOL_HELP = (
    "what the method is handed: anonymous (the ranked protocol: body dimensions in a seeded "
    "order under neutral labels, no task id) or named (names, documented order, task id)"
)


def board_folder(board: Path | None) -> Path:
    """``--board`` as given, or the repository's ``leaderboard/`` (never the working directory's)."""
    from xdio_bench.paths import leaderboard_root

    return board if board is not None else leaderboard_root()


BOARD_HELP = "the leaderboard folder (results/, cards/; default: the repository's leaderboard/)"


def print_summary(results: dict, task_ids: list[str]) -> None:
    view = Table(title=f"{results['method']}: normalised score (1 = expert, 0 = random)")
    for col in ("task", "seeds", "score mean ± std", "IQM [95% CI]", "success", "progress", "map error"):
        view.add_column(col)
    for task_id in task_ids:
        row = results["summary"].get(task_id)
        if row is None:
            continue
        if "mean" not in row:
            reasons = {r["error"] for r in results["runs"] if r["task"] == task_id and r["error"]}
            view.add_row(task_id.split("/")[1], "0", "—", "—", "—", "—", "; ".join(sorted(reasons))[:60])
            continue
        error = f"{100 * row['map_error']:.2f} cm" if row.get("map_error") is not None else "—"
        view.add_row(
            task_id.split("/")[1],
            str(row["n_seeds"]),
            f"{row['mean']:.3f} ± {row['std']:.3f}",
            f"{row['iqm']:.3f} [{row['iqm_ci_low']:.3f}, {row['iqm_ci_high']:.3f}]",
            f"{row['success_rate']:.0%}",
            f"{row['progress']:.0%}" if row.get("progress") is not None else "—",
            error,
        )
    console.print(view)
