"""The leaderboard's commands of ``xdio-bench``: ``submit``, ``leaderboard``, ``dials``, ``verify``.
Thin typer wrappers over :mod:`xdio_bench.leaderboard`; registered on the app by ``xdio_bench.cli``."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.table import Table

from xdio_bench.cli_base import (
    BOARD_HELP,
    app,
    board_folder,
    console,
    err_console,
    user_errors,
)


@app.command("submit")
@user_errors
def submit_results(
    results_file: Path,
    card: Path | None = typer.Option(
        None, help="the method card (YAML; leaderboard/SCHEMA.md); default: the board's card of --name"
    ),
    name: str | None = typer.Option(None, help="entry name (a slug; default: the card's name)"),
    board: Path | None = typer.Option(None, help=BOARD_HELP),
    replace: bool = typer.Option(False, "--replace", help="replace an existing entry of that name"),
) -> None:
    """Validate a results file and its method card, recomputing every figure, and add them to the
    leaderboard."""
    from xdio_bench.leaderboard import submit

    done = submit(results_file, board_folder(board), card, name, replace)
    if done.replaced:
        err_console.print(f"[yellow]replaced[/] {done.replaced}", highlight=False, soft_wrap=True)
    console.print(f"entry written: {done.target} (card {done.card})", highlight=False, soft_wrap=True)


@app.command("leaderboard")
@user_errors
def show_leaderboard(
    board: Path | None = typer.Option(None, help=BOARD_HELP),
    out: Path | None = typer.Option(None, help="write the Markdown table here"),
    html: Path | None = typer.Option(None, help="write the static web board into this folder"),
    media: Path | None = typer.Option(
        None, help="renders: MEDIA/<entry>/*.mp4|*.gif|*.png are linked from each entry's page"
    ),
) -> None:
    """Render every valid entry into one table (Markdown), and optionally a static web board."""
    from xdio_bench._io import atomic_write_bytes
    from xdio_bench.leaderboard import collect, render_markdown

    board = board_folder(board)
    entries = collect(board)
    table = render_markdown(entries)
    for name, reason in sorted(entries.invalid.items()):
        err_console.print(f"[yellow]invalid entry {name}:[/] {reason}", highlight=False, soft_wrap=True)
    if out:
        atomic_write_bytes(out, table.encode())
    if html:
        from xdio_bench.leaderboard.site import write_site

        index = write_site(entries, html, media)
        err_console.print(f"web board: {index}", highlight=False, soft_wrap=True)
    else:
        typer.echo(table, nl=False)


@app.command("dials")
@user_errors
def show_dials(
    board: Path | None = typer.Option(None, help=BOARD_HELP),
    protocol: str = typer.Option("anonymous", help="the track: anonymous (ranked) or named"),
    as_json: bool = typer.Option(False, "--json", help="print the tables as JSON"),
) -> None:
    """Per dial: the ceiling and best learning-free map per level, each method's retained headroom
    per level, its area and breaking point with 95 % intervals (docs/dials.md)."""

    from xdio_bench.leaderboard import HEADROOM_MARGIN, collect
    from xdio_bench.leaderboard.dials import dial_tables, summary_texts
    from xdio_bench.tasks import get_task

    if protocol not in ("anonymous", "named"):
        raise typer.BadParameter(f"--protocol must be anonymous or named, got {protocol!r}")
    tables = dial_tables(collect(board_folder(board)), protocol)
    if as_json:
        typer.echo(json.dumps(tables, indent=1))
        return

    def num(x):
        return "—" if x is None else f"{x:.2f}"

    for dial, t in tables.items():
        levels = t["level_ids"]
        head = Table(
            title=f"{dial} ({protocol} track): retained headroom per level, ranked by area; † a level "
            f"a map that learns nothing solves (headroom < {HEADROOM_MARGIN})",
            title_justify="left",
        )
        head.add_column("", no_wrap=True)
        for label in t["labels"]:
            head.add_column(label, justify="right")
        head.add_column("area [95 % CI]", justify="right")
        head.add_column(f"breaks (r < {t['break_at']})", justify="right")
        refs = t["references"]
        head.add_row("ceiling", *[num(refs[x]["ceiling"]) if refs[x] else "—" for x in levels], "", "")
        head.add_row(
            "best learning-free",
            *[
                num(refs[x]["best_no_learning_score"]) + ("" if refs[x]["tests_correspondence"] else " †")
                if refs[x]
                else "—"
                for x in levels
            ],
            "",
            "",
        )
        for name, c in t["curves"].items():
            head.add_row(name, *[num(c["retained"].get(x)) for x in levels], *summary_texts(c))
        console.print(head)
        if t["unreferenced_levels"]:
            console.print(
                "  no summaries yet: the ceiling or a learning-free map of the dials suite has no run on "
                + ", ".join(t["unreferenced_levels"]),
                highlight=False,
                soft_wrap=True,
            )
        missing = {n: c["missing"] for n, c in t["curves"].items() if c["missing"]}
        if missing and not t["unreferenced_levels"]:
            console.print(
                "  no summaries yet (levels without runs): "
                + "; ".join(f"{n}: {', '.join(get_task(m).key for m in ms)}" for n, ms in missing.items()),
                highlight=False,
                soft_wrap=True,
            )


@app.command("verify")
@user_errors
def verify_entry(
    entry: str = typer.Argument(..., help="entry name on the board, or a results file"),
    card: Path | None = typer.Option(None, help="the card of a results file given by path"),
    rerun: int = typer.Option(0, help="re-run K sampled (task, seed) runs and compare returns"),
    sample_seed: int = typer.Option(0, help="seed of the sample of runs"),
    task: str | None = typer.Option(None, help="sample only runs of this task"),
    board: Path | None = typer.Option(None, help=BOARD_HELP),
) -> None:
    """Validate an entry (every figure recomputed) and optionally re-run sampled runs of it."""
    import time

    from xdio_bench.leaderboard import collect, load_entry, shared_with, validate
    from xdio_bench.leaderboard.rerun import DIFFERS, SAME, sample_runs
    from xdio_bench.leaderboard.rerun import rerun as rerun_runs
    from xdio_bench.seeding import host, host_label

    path = Path(entry)
    board = board_folder(board)
    found = load_entry(board, entry) if not path.suffix == ".json" else validate(path, card)
    n_runs = len(found.results["runs"])
    console.print(
        f"{found.name}: valid ({n_runs} runs, track {found.track}; every score recomputed from "
        "its returns and the shipped references)",
        highlight=False,
        soft_wrap=True,
    )
    for note in found.notes:
        console.print(f"  note: {note}", highlight=False, soft_wrap=True)
    shared = shared_with(found, collect(board).entries)
    for other, runs in shared.items():
        console.print(
            f"  [yellow]shares runs[/] with {other}: {len(runs)} run(s), e.g. "
            f"{runs[0][0].split('/')[1]} seed {runs[0][1]} (leaderboard/SCHEMA.md, one entry, one set "
            "of runs)",
            highlight=False,
            soft_wrap=True,
        )
    if rerun <= 0:
        return
    picks = sample_runs(found, rerun, sample_seed, task)
    console.print(
        f"re-running {len(picks)} run(s) drawn with --sample-seed {sample_seed} on a "
        f"{host_label(host())} host: " + ", ".join(f"{t.split('/')[1]} seed {s}" for t, s in picks),
        highlight=False,
        soft_wrap=True,
    )
    start = time.perf_counter()
    outcomes = rerun_runs(
        found,
        picks,
        lambda o: err_console.print(
            f"  {o.task.split('/')[1]} seed {o.seed} done ({o.seconds:.0f} s)", highlight=False
        ),
    )
    colour = {SAME: "green", DIFFERS: "red"}
    for o in outcomes:
        rerun_score = "—" if o.rerun_score is None else f"{o.rerun_score:.6f}"
        console.print(
            f"  {o.task.split('/')[1]} seed {o.seed}: [{colour.get(o.verdict, 'yellow')}]{o.verdict}[/] "
            f"max |Δ return| {o.max_abs_diff:.3g} (score recorded {o.recorded_score:.6f}, rerun "
            f"{rerun_score}; recorded on {host_label(o.recorded_host)})" + (f": {o.why}" if o.why else ""),
            highlight=False,
            soft_wrap=True,
        )
    bad = [o for o in outcomes if not o.ok]
    console.print(
        f"{len(outcomes) - len(bad)}/{len(outcomes)} re-runs agree with the entry "
        f"({time.perf_counter() - start:.0f} s; the verdicts: docs/specification.md §6)",
        highlight=False,
        soft_wrap=True,
    )
    if bad:
        raise typer.Exit(1)
