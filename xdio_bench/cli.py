"""``xdio-bench``: the benchmark's command line (docs/specification.md §8).

It parses arguments, calls the library, and prints; the work is done by public functions
(:mod:`xdio_bench.evaluation.runner`, :mod:`xdio_bench.data`, :mod:`xdio_bench.leaderboard`, ...).
A user's mistake (an unknown task, method or domain, a corrupted dataset, a bad state map) ends
in one line naming the culprit and a non-zero exit, never a traceback.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import typer
from rich.table import Table

from xdio_bench.cli_base import (
    BOARD_HELP,
    METHOD_HELP,
    PROTOCOL_HELP,
    app,
    board_folder,
    console,
    err_console,
    print_summary,
    user_errors,
)
from xdio_bench.evaluation.config import check_option, load_overrides


def compact_tasks(names: Sequence[str]) -> str:
    """Domain task names in a few characters: ``wall-E, wall-N`` as ``wall-E/N``."""
    prefixes = {n.rsplit("-", 1)[0] for n in names}
    if len(names) > 1 and len(prefixes) == 1 and all("-" in n for n in names):
        return f"{prefixes.pop()}-" + "/".join(n.rsplit("-", 1)[1] for n in names)
    return ", ".join(names)


@app.command("list")
def list_tasks() -> None:
    """List the cross-domain tasks (domains, splits), the dials, and the domains."""
    from xdio_bench.tasks import DIALS, DOMAINS, TASKS

    # Ids are never wrapped or cut (they are what a user copies): 80 columns hold every row.
    table = Table(title="Cross-domain tasks (proxy-j / inference-j: the j-th domain task listed)")
    table.add_column("id", no_wrap=True, min_width=max(len(t.env_id) for t in TASKS.values()))
    for col in ("expert → agent", "proxy tasks", "inference tasks"):
        table.add_column(col, overflow="fold")
    for t in TASKS.values():
        table.add_row(
            t.env_id, f"{t.expert} → {t.agent}", compact_tasks(t.proxy), compact_tasks(list(t.inference.values()))
        )
    console.print(table)
    dials = Table(title="Dials (docs/dials.md): levels, easiest first")
    dials.add_column("dial", no_wrap=True)
    dials.add_column("levels (task keys)")
    for name, levels in DIALS.items():
        dials.add_row(name, ", ".join(levels))
    console.print(dials)
    domains = Table(title="Domains")
    domains.add_column("id", no_wrap=True, min_width=max(len(d.env_id) for d in DOMAINS.values()))
    for col in ("state dims (body + goal)", "description"):
        domains.add_column(col, overflow="fold")
    for d in DOMAINS.values():
        structure = d.make().state_structure
        domains.add_row(
            d.env_id, f"{structure.dim} ({structure.body_dim} + {structure.dim - structure.body_dim})", d.description
        )
    console.print(domains)


@app.command("eval")
@user_errors
def eval_method(
    method: str = typer.Argument(..., help=METHOD_HELP),
    task: list[str] | None = typer.Option(None, "--task", help="task (repeatable); default: all"),
    seeds: int = typer.Option(5, help="number of seeds (0..N-1)"),
    seed_start: int = typer.Option(0, help="first seed"),
    num_demos: int | None = typer.Option(None, help="inference demos K (default all: 200 a task, 400 on M-A2A-v1)"),
    num_proxy: int | None = typer.Option(None, help="proxy tasks M (1..4; default all)"),
    alpha: int = typer.Option(0, help="BCO(alpha) post-demonstration iterations (0: plain BCO)"),
    protocol: str = typer.Option("anonymous", help=PROTOCOL_HELP),
    out: Path | None = typer.Option(
        None, help="results file (default results/<method name>.json; -named.json in the named protocol)"
    ),
    resume: bool = typer.Option(
        True,
        help="skip runs already finished in --out (--no-resume reruns "
        "them; the file's runs of other tasks and seeds are kept)",
    ),
    config: Path | None = typer.Option(
        None, help="YAML file of BCO hyperparameter overrides (fields of xdio_bench.evaluation.bco.BCOConfig)"
    ),
) -> None:
    """Score a correspondence method on tasks x seeds (docs/specification.md §6) and write a results file."""
    failed = _evaluate(method, task, seeds, seed_start, num_demos, num_proxy, alpha, out, resume, config, protocol)
    if failed:
        raise typer.Exit(1)


def _evaluate(
    method: str,
    task: list[str] | None,
    seeds: int,
    seed_start: int,
    num_demos: int | None,
    num_proxy: int | None,
    alpha: int,
    out: Path | None,
    resume: bool,
    config: Path | None,
    protocol: str = "anonymous",
) -> int:
    """``eval``'s work with a progress bar; return the number of failed runs."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from xdio_bench.evaluation.runner import plan_evaluation, run_evaluation

    plan = plan_evaluation(
        method,
        task,
        seeds=seeds,
        seed_start=seed_start,
        num_demos=num_demos,
        num_proxy=num_proxy,
        alpha=alpha,
        out=out,
        resume=resume,
        overrides=load_overrides(config) if config else None,
        protocol=protocol,
    )
    for note in plan.notes:
        err_console.print(note)
    name = plan.method.name
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(*columns, console=err_console) as progress:
        bar = progress.add_task(name, total=plan.units)

        def run_done(t, r) -> None:
            if r.status != "ok":
                progress.advance(bar, len(t.inference_splits) - len(r.inference))
                err_console.print(f"[yellow]{r.status}:[/] {r.error}", highlight=False, soft_wrap=True)

        results = run_evaluation(
            plan,
            on_run_start=lambda t, s: progress.update(bar, description=f"{name} {t.key} seed {s}"),
            on_inference_done=lambda split: progress.advance(bar),
            on_run_done=run_done,
        )
    print_summary(results, [t.env_id for t in plan.tasks])
    console.print(f"results: {plan.out}")
    failed = plan.failed()
    if failed:
        err_console.print(f"[red]{len(failed)} run(s) failed[/]; see {plan.out}")
    return len(failed)


@app.command("problem")
@user_errors
def show_problem(
    task: str = typer.Argument(..., help="task, e.g. VC-R2R"),
    seed: int = typer.Option(0, help="run seed (it draws the proxy tasks, the demos and the anonymous order)"),
    protocol: str = typer.Option("anonymous", help=PROTOCOL_HELP),
    num_demos: int | None = typer.Option(None, help="inference demos K (default all)"),
    num_proxy: int | None = typer.Option(None, help="proxy tasks M (default all)"),
) -> None:
    """Print what a method is handed for one (task, seed) in a protocol (docs/specification.md §5)."""
    from xdio_bench.evaluation.anonymity import check_protocol, describe, handed_problem
    from xdio_bench.evaluation.problem import build_problem

    check_option("--seed", seed, 0)
    check_protocol(protocol)  # before the data are read, like every command's options
    named, _hidden = build_problem(task, seed=seed, num_proxy=num_proxy, num_demos=num_demos)
    problem, relabelling = handed_problem(named, protocol, seed, privileged=False)
    for line in describe(problem, relabelling):
        console.print(line, highlight=False, soft_wrap=True, markup=False)


@app.command("render")
@user_errors
def render_run(
    method: str = typer.Argument(..., help="leaderboard entry (leaderboard/results/<name>.json) or " + METHOD_HELP),
    task: str = typer.Option(..., "--task", help="task, e.g. V-R2R"),
    seed: int = typer.Option(0, help="the seed of the run to film"),
    out: Path = typer.Option(
        Path("renders"), help="writes OUT/<entry>/<task>-seed<S>-<split>.{mp4,gif,json} and -paths.png"
    ),
    split: list[str] | None = typer.Option(
        None, "--split", help="inference split (repeatable, or 'all'); default: the first"
    ),
    size: int = typer.Option(240, help="panel width and height in pixels"),
    fps: int | None = typer.Option(
        None,
        help="frames per second of the video (default: 10 for the "
        "arms, 5x slow motion; 20 for the legged bodies, real time)",
    ),
    episode: int = typer.Option(0, help="which demo and which evaluation episode of the policy"),
    config: Path | None = typer.Option(
        None,
        help="YAML file of BCO overrides (a quick look at a smaller "
        "budget; the policy is then not the one eval scored)",
    ),
    board: Path | None = typer.Option(None, help=BOARD_HELP),
    protocol: str | None = typer.Option(
        None,
        help="with a method: " + PROTOCOL_HELP + " (default anonymous); "
        "an entry is filmed in the protocol its runs were made in",
    ),
) -> None:
    """Film one run: the expert's demo, the demo mapped into the agent's body, and the BCO policy
    trained on it, side by side (MP4 and GIF), and their task-space paths (PNG)."""
    from dataclasses import replace

    from xdio_bench.render import bco_config, render, resolve_source
    from xdio_bench.tasks import get_task

    source = resolve_source(method, board_folder(board) / "results", protocol)
    bco = replace(bco_config(source, get_task(task)), **load_overrides(config)) if config else None
    for r in render(
        source,
        task,
        seed,
        out,
        splits=split,
        size=size,
        fps=fps,
        episode=episode,
        config=bco,
        progress=lambda message: err_console.print(message, highlight=False),
    ):
        recorded = "" if r.recorded_return is None else f" (recorded {r.recorded_return:.2f})"
        console.print(
            f"{r.split}: policy return {r.policy_return:.2f}{recorded}, {r.frames} frames in "
            f"{r.seconds:.1f} s: {r.files['mp4']}, .gif, -paths.png",
            highlight=False,
        )


@app.command("diagnose")
@user_errors
def diagnose(
    task: str = typer.Argument(..., help="task, e.g. V-R2R"),
    seed: int = typer.Option(0, help="the seed of the data draw, the inverse model and BC"),
    distortion: list[str] | None = typer.Option(
        None, "--distortion", help="as-is, single-demo, tempo-F, noise-F (repeatable; default: the standard nine)"
    ),
    split: list[str] | None = typer.Option(None, "--split", help="inference split (repeatable; default: all)"),
    alpha: int = typer.Option(0, help="BCO(alpha) iterations of the imitation step"),
    out: Path = typer.Option(Path("tolerance"), help="writes OUT/<task>[-alphaN].json"),
) -> None:
    """A task's tolerance profile: self-demo through BCO under controlled distortions (tempo,
    state noise, a single demo), so you see how exact a map must be here (docs/tolerance.md)."""
    from xdio_bench._io import atomic_write_json
    from xdio_bench.evaluation.bco import task_config
    from xdio_bench.evaluation.diagnose import (
        DISTORTIONS,
        check_distortion,
        profile_rows,
        resume_profile,
        tolerance_profile,
    )
    from xdio_bench.evaluation.results import provenance
    from xdio_bench.tasks import get_task

    check_option("--seed", seed, 0)
    check_option("--alpha", alpha, 0)
    the_task = get_task(task)
    names = [check_distortion(d) for d in (distortion or DISTORTIONS)]
    config = task_config(the_task, alpha_iterations=alpha)
    target = out / f"{the_task.key}{f'-alpha{alpha}' if alpha else ''}.json"
    done, split = resume_profile(target, the_task, seed, config, split)
    profile = tolerance_profile(
        the_task,
        seed=seed,
        distortions=[n for n in names if n not in done],
        splits=split,
        config=config,
        on_done=lambda d, s: err_console.print(f"{d} {s} done", highlight=False),
    )
    profile["distortions"] = {**done, **profile["distortions"]}
    profile["provenance"] = provenance()
    atomic_write_json(target, profile, strict=True)
    view = Table(title=f"{the_task.env_id}: self-demo under distortion (seed {seed}, {', '.join(profile['splits'])})")
    for col in ("distortion", "score", "success", "progress"):
        view.add_column(col)
    for row in profile_rows(profile):
        view.add_row(row["distortion"], f"{row['score']:.3f}", f"{row['success_rate']:.0%}", f"{row['progress']:.0%}")
    console.print(view)
    console.print(f"profile: {target}", highlight=False)


# The other commands register themselves on `app`: the data and experts subcommands, the
# board's (submit, leaderboard, dials, verify) and the experiments' (sweep, suites, collect,
# store-import, store-prune, report).
import xdio_bench.cli_board  # noqa: E402,F401
import xdio_bench.cli_data  # noqa: E402,F401
import xdio_bench.cli_experiments  # noqa: E402,F401


def main() -> None:  # pragma: no cover
    app()


if __name__ == "__main__":
    main()
