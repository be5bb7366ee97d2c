"""The experiment commands of ``xdio-bench`` (``sweep``, ``suites``, ``collect``, ``store-import``,
``store-prune``, ``report``): thin typer wrappers over :mod:`xdio_bench.experiments`; registered on the app by
``xdio_bench.cli`` (imported at its end)."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

from xdio_bench.cli_base import (
    METHOD_HELP,
    PROTOCOL_HELP,
    UserError,
    app,
    board_folder,
    console,
    err_console,
    print_summary,
    user_errors,
)
from xdio_bench.evaluation.config import load_overrides


def _entries(board: Path | None) -> Path:
    """``--board`` (the entries' results files), default the repository's leaderboard/results."""
    return board if board is not None else board_folder(None) / "results"


SUITE_HELP = (
    "a shipped suite (table1, table2, figures, self-demo, upper-bound, paper, dials, smoke) or a YAML "
    "file of one; `--suite list` (or `xdio-bench suites`) lists them"
)


def _print_suites() -> None:
    from xdio_bench.experiments.suites import available_suites, expand, load_suite

    view = Table(title="Suites (xdio-bench sweep --suite NAME [--method M]; or a YAML file of the same schema)")
    for col in ("suite", "runs", "description"):
        view.add_column(col)
    for name, description in available_suites().items():
        view.add_row(name, str(len(expand(load_suite(name)))), description)
    console.print(view)


@app.command("suites")
@user_errors
def suites() -> None:
    """List the shipped suites (the paper's grids) with their number of runs."""
    _print_suites()


@app.command("sweep")
@user_errors
def sweep(
    suite: str | None = typer.Option(None, "--suite", help=SUITE_HELP),
    method: list[str] | None = typer.Option(
        None, "--method", help="method (repeatable): " + METHOD_HELP + "; with --suite it replaces the suite's methods"
    ),
    task: list[str] | None = typer.Option(
        None, "--task", help="task (repeatable); default: all, or the suite's; with --suite it keeps only these"
    ),
    seeds: int | None = typer.Option(None, help="number of seeds, from --seed-start (default 10, or the suite's)"),
    seed_start: int = typer.Option(0, help="first seed"),
    num_demos: int | None = typer.Option(None, help="inference demos K (not with --suite)"),
    num_proxy: int | None = typer.Option(None, help="proxy tasks M (not with --suite)"),
    alpha: int = typer.Option(0, help="BCO(alpha) iterations (not with --suite)"),
    protocol: str = typer.Option("anonymous", help=PROTOCOL_HELP),
    config: Path | None = typer.Option(None, help="YAML file of BCO overrides (laid over the suite's)"),
    store: Path | None = typer.Option(
        None, help="the run store (default OUT_DIR/store); any number of sweeps may share one"
    ),
    out_dir: Path = typer.Option(Path("results"), help="results files built from the store, one per entry"),
    workers: int | None = typer.Option(
        None, min=1, help="run on a local Ray with this many CPUs (default: in this process, no Ray)"
    ),
    address: str | None = typer.Option(None, help="run on a running Ray cluster: auto or HOST:PORT"),
) -> None:
    """Run a grid (a suite, or methods x tasks x seeds) into a run store, skipping what it holds,
    then build the results files from the store. Kill it anywhere and start it again: finished
    runs are kept, the rest run."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from xdio_bench.evaluation.results import load_results
    from xdio_bench.experiments.collect import CollectError, collect
    from xdio_bench.experiments.executor import run_units
    from xdio_bench.experiments.store import RunStore
    from xdio_bench.experiments.sweep import plan_sweep

    if suite in ("", "list"):
        _print_suites()
        return
    overrides = load_overrides(config) if config else {}
    chosen = plan_sweep(suite, method, task, seeds, seed_start, num_demos, num_proxy, alpha, protocol, overrides)
    units = chosen.units
    run_store = RunStore(store or out_dir / "store")

    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(*columns, console=err_console) as progress:
        bar = progress.add_task("runs", total=None)

        def started(n: int) -> None:
            progress.update(bar, total=n, description=f"{n} runs ({len(units) - n} stored)")

        def done(unit, outcome, error) -> None:
            progress.advance(bar)
            if error is not None:
                err_console.print(
                    f"[red]error:[/] {unit.method} {unit.task} seed {unit.seed}: {error}",
                    highlight=False,
                    soft_wrap=True,
                )
            elif outcome["run"]["status"] != "ok":
                err_console.print(
                    f"[yellow]{outcome['run']['status']}:[/] {outcome['run']['error']}", highlight=False, soft_wrap=True
                )

        report = run_units(units, run_store, workers=workers, address=address, on_start=started, on_done=done)
    if report.stale:
        err_console.print(f"{len(report.stale)} stored run(s) were built from datasets since rebuilt: ran them again")
    try:
        built = collect(run_store, out_dir, chosen.entries, any_task=chosen.any_task)
    except CollectError as e:
        raise UserError(f"{e} (every run is in the store {run_store.root})") from None
    failed = 0
    for path in built.written.values():
        results = load_results(path)
        print_summary(results, list(results["summary"]))
        failed += sum(r["status"] == "failed" for r in results["runs"])
    console.print(
        f"{report.ran} run(s) done, {report.skipped} already stored in {run_store.root}; "
        f"results: {', '.join(str(p) for p in built.written.values()) or 'none'}"
    )
    if failed or report.errors:
        err_console.print(f"[red]{failed + len(report.errors)} run(s) failed[/]")
        raise typer.Exit(1)


@app.command("collect")
@user_errors
def collect_results(
    store: Path = typer.Argument(..., help="the run store"),
    out: Path = typer.Option(..., "--out", help="folder of the results files to build"),
    suite: str | None = typer.Option(
        None,
        help="build this suite's entries (e.g. paper, "
        "into leaderboard/results): each holds every stored run of "
        "its method, settings and tasks",
    ),
    protocol: str | None = typer.Option(
        None, help="with --suite: its grid in this protocol (named: the board's named track)"
    ),
) -> None:
    """Build results files (one per entry) from a run store, leaving out and listing stale runs
    (built from datasets rebuilt since). Replaces `merge` and the part files."""
    from xdio_bench.evaluation.anonymity import check_protocol
    from xdio_bench.experiments.collect import CollectError, collect
    from xdio_bench.experiments.store import RunStore
    from xdio_bench.experiments.suites import expand, in_protocol, load_suite

    if not store.is_dir():
        raise UserError(f"store {store}: not a folder" if store.exists() else f"store {store}: no such folder")
    if protocol is not None and not suite:
        raise UserError("--protocol needs --suite (a store's runs record their own protocol)")
    chosen = load_suite(suite) if suite else None
    if chosen is not None and protocol is not None:
        chosen = in_protocol(chosen, check_protocol(protocol))
    units = expand(chosen) if chosen is not None else None
    try:
        report = collect(RunStore(store), out, units)
    except CollectError as e:
        raise UserError(str(e)) from None
    for _name, path in report.written.items():
        console.print(f"{path}", highlight=False)
    if report.stale:
        runs = ", ".join(f"{r.method} {r.task} seed {r.seed}" for r in report.stale)
        err_console.print(
            f"left out {len(report.stale)} stale run(s), built from since-rebuilt data: {runs}",
            highlight=False,
            soft_wrap=True,
        )
    if report.missing:
        err_console.print(
            "not in the store yet: " + ", ".join(f"{n} ({k} runs)" for n, k in sorted(report.missing.items())),
            highlight=False,
            soft_wrap=True,
        )
    console.print(f"{len(report.written)} results file(s) in {out}")


@app.command("store-import")
@user_errors
def store_import(
    files: list[Path] = typer.Argument(..., help="results files (e.g. leaderboard/results/*.json)"),
    store: Path = typer.Option(..., help="the run store"),
    overwrite: bool = typer.Option(False, help="replace runs the store already holds"),
) -> None:
    """Put the runs of results files into a run store (to continue a sweep from shipped entries)."""
    from xdio_bench.evaluation.results import ResultsError
    from xdio_bench.experiments.store import RunStore, import_results

    try:
        added, kept = import_results(files, RunStore(store), overwrite)
    except ResultsError as e:
        raise UserError(str(e)) from None
    console.print(f"{added} run(s) stored, {kept} already there: {store}")


@app.command("store-prune")
@user_errors
def store_prune(
    files: list[Path] = typer.Argument(
        ..., help="results files whose runs are landed (e.g. leaderboard/results/gw.json)"
    ),
    store: Path = typer.Option(..., help="the run store"),
    dry_run: bool = typer.Option(False, help="list what would be removed; remove nothing"),
) -> None:
    """Remove from a run store the runs these results files hold, each only if it is the file's run
    field for field (after landing an entry, so the store keeps only what the board lacks)."""
    from xdio_bench.evaluation.results import ResultsError
    from xdio_bench.experiments.store import RunStore, prune_held

    try:
        removed, differ = prune_held(files, RunStore(store), dry_run)
    except ResultsError as e:
        raise UserError(str(e)) from None
    for path in differ:
        err_console.print(
            f"kept {path}: a run of a key these files hold, with other contents", highlight=False, soft_wrap=True
        )
    verb = "would be removed" if dry_run else "removed"
    console.print(f"{len(removed)} run(s) {verb}, {len(differ)} kept apart: {store}", highlight=False)
    if differ:
        raise typer.Exit(1)


report_app = typer.Typer(help="docs/results.md, its figures and the leaderboard table, from the entries.")
app.add_typer(report_app, name="report")


@report_app.callback(invoke_without_command=True)
@user_errors
def report(
    ctx: typer.Context,
    board: Path | None = typer.Option(
        None, help="the entries' results files (default: the repository's leaderboard/results)"
    ),
    docs: Path | None = typer.Option(
        None,
        help="holds results_intro.md and results_analysis.md; "
        "results.md and figures/ are written here (default: the "
        "repository's docs/)",
    ),
    readme: Path | None = typer.Option(
        None, help="the leaderboard table (default: the repository's leaderboard/README.md)"
    ),
    figures: bool = typer.Option(True, help="redraw docs/figures/*.png"),
    check: bool = typer.Option(
        False, help="write nothing; exit 1 if results.md or the leaderboard table differ from what the entries give"
    ),
) -> None:
    """Rebuild docs/results.md (byte for byte from the entries), the K and M figures and
    leaderboard/README.md, every entry checked as `submit` checks it."""
    from xdio_bench.evaluation.results import ResultsError
    from xdio_bench.experiments.report import checked_board, leaderboard_table, results_doc, write_report

    if ctx.invoked_subcommand is not None:
        return
    from xdio_bench.paths import docs_root

    board, docs = _entries(board), docs if docs is not None else docs_root()
    readme = readme if readme is not None else board_folder(None) / "README.md"
    for name in ("results_intro.md", "results_analysis.md"):
        if not (docs / name).is_file():
            raise UserError(f"{docs / name}: no such file (--docs is the folder holding it)")
    try:
        if check:
            stale = [
                str(p)
                for p, text in (
                    (docs / "results.md", results_doc(checked_board(board), docs)),
                    (readme, leaderboard_table(board)),
                )
                if not p.exists() or p.read_text() != text
            ]
            if stale:
                err_console.print(f"[red]out of date:[/] {', '.join(stale)} (run `xdio-bench report`)", highlight=False)
                raise typer.Exit(1)
            console.print("results.md and the leaderboard table are current")
            return
        written = write_report(board, docs, readme, figures)
    except ResultsError as e:
        raise UserError(str(e)) from None
    console.print("written: " + ", ".join(str(p) for p in written), highlight=False)


@report_app.command("paired")
@user_errors
def paired(
    a: str = typer.Argument(..., help="entry A (e.g. xdio)"),
    b: str = typer.Argument(..., help="entry B"),
    task: str = typer.Option(..., help="task, e.g. M-R2R"),
    board: Path | None = typer.Option(
        None, help="the entries' results files (default: the repository's leaderboard/results)"
    ),
) -> None:
    """Paired seed-by-seed comparison of two entries on one task: the mean per-seed difference
    A − B, its 95 % bootstrap interval (10 000 resamples of the seeds) and A's wins."""
    from xdio_bench.evaluation.results import ResultsError
    from xdio_bench.experiments.report import paired_difference, per_seed_scores

    board = _entries(board)
    try:
        d = paired_difference(per_seed_scores(board, a, task), per_seed_scores(board, b, task))
    except ResultsError as e:
        raise UserError(str(e)) from None
    typer.echo(
        f"{task}: {a} − {b} = {d['mean']:+.3f} [{d['ci_low']:+.3f}, {d['ci_high']:+.3f}] "
        f"({a} better on {d['wins']}/{d['n_seeds']} seeds)"
    )
