"""``xdio-bench``: the benchmark's command line (docs/specification.md §8).

It parses arguments, calls the library, and prints; the work is done by public functions
(:mod:`xdio_bench.evaluation.runner`, :mod:`xdio_bench.data`, :mod:`xdio_bench.leaderboard`, ...).
A user's mistake (an unknown task, method or domain, a corrupted dataset, a bad state map) ends
in one line naming the culprit and a non-zero exit, never a traceback.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import typer
from rich.table import Table

from xdio_bench.cli_base import (
    BOARD_HELP,
    METHOD_HELP,
    PROTOCOL_HELP,
    UserError,
    app,
    board_folder,
    console,
    data_app,
    err_console,
    experts_app,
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


@data_app.command("verify")
@user_errors
def data_verify() -> None:
    """Check every dataset file against the manifest (size and sha256)."""
    from xdio_bench.data.store import data_root, verify_all

    report = verify_all()
    bad = [(k, e) for k, e in report if e]
    for _, e in bad:
        err_console.print(f"[red]FAIL[/] {e}", highlight=False, soft_wrap=True)
    total = sum((data_root() / k).stat().st_size for k, e in report if not e)
    console.print(f"{len(report) - len(bad)}/{len(report)} files verified under {data_root()} ({total / 1e6:.1f} MB)")
    if bad:
        raise typer.Exit(1)


@data_app.command("info")
@user_errors
def data_info(markdown: bool = typer.Option(False, help="print a Markdown table")) -> None:
    """Per file: trajectories, length mean/min/max, size; and the total shipped size."""
    from xdio_bench.data.store import data_root, load_manifest

    files = load_manifest()["files"]
    rows = [
        (
            k,
            str(e["n_trajectories"]),
            f"{e['length_mean']:.1f}",
            str(e["length_min"]),
            str(e["length_max"]),
            f"{e['bytes'] / 1e3:.0f}",
        )
        for k, e in sorted(files.items())
    ]
    header = ("file", "trajectories", "mean length", "min", "max", "kB")
    total = sum(e["bytes"] for e in files.values())
    if markdown:
        console.print("| " + " | ".join(header) + " |\n|" + "---|" * len(header), markup=False)
        for row in rows:
            console.print("| " + " | ".join(row) + " |", markup=False)
    else:
        view = Table(title=f"datasets under {data_root()}")
        for col in header:
            view.add_column(col)
        for row in rows:
            view.add_row(*row)
        console.print(view)
    console.print(f"{len(files)} files, {total / 1e6:.2f} MB in all", markup=False)


@data_app.command("build")
@user_errors
def data_build(
    domain: str = typer.Argument(..., help="domain to rebuild, e.g. Reacher2"),
    check: bool = typer.Option(False, help="regenerate in memory and compare with the manifest instead of writing"),
    task: list[str] | None = typer.Option(
        None, "--task", help="only this domain task's file (repeatable), e.g. detour-45"
    ),
) -> None:
    """Regenerate a domain's datasets (and the references of tasks it is the agent of) from the
    recorded seeds."""
    from rich.progress import Progress

    from xdio_bench.data import builder
    from xdio_bench.data.store import data_root
    from xdio_bench.tasks import get_domain

    get_domain(domain)
    pairs = builder.required_files(domain)
    if not pairs:
        raise UserError(f"domain {domain} is used by no task")
    if task:
        unknown = sorted(set(task) - {t for _, t in pairs})
        if unknown:
            raise UserError(
                f"--task {unknown[0]}: no task uses {domain}'s {unknown[0]}; valid: {', '.join(t for _, t in pairs)}"
            )
        pairs = [p for p in pairs if p[1] in task]
    with Progress(console=console) as progress:
        bar = progress.add_task(f"{domain}", total=sum(builder.trajectories_per_file(d, t) for d, t in pairs))

        def advance(name: str, done: int, total: int) -> None:
            progress.update(bar, advance=1, description=name)

        if check:
            mismatched = builder.check_files(pairs, progress=advance)
            if mismatched:
                from xdio_bench.seeding import host, host_label

                built = sorted(set(mismatched.values()))
                raise UserError(
                    f"regenerated data differs from the manifest: {', '.join(mismatched)} (host "
                    f"of the build: {', '.join(built)}; of this machine: {host_label(host())}; "
                    "a PPO expert's episodes agree only between hosts of one kind, docs/specification.md §6)"
                )
            console.print(f"{len(pairs)} files of {domain} reproduce their manifest sha256 exactly")
            return
        builder.build_domain(domain, progress=advance, tasks=task)
    console.print(f"rebuilt {len(pairs)} files of {domain} under {data_root()}")


@data_app.command("export-minari")
@user_errors
def data_export_minari(
    out: Path = typer.Argument(
        ..., help="folder to write the Minari datasets into (Minari's data root while exporting)"
    ),
    domain: list[str] | None = typer.Option(None, "--domain", help="only this domain's files (repeatable)"),
) -> None:
    """Write every shipped dataset as a Minari dataset (xdio/<domain>/<task>-v0), with its env
    spec, reference scores and manifest entry; needs `pip install xdio-bench[minari]`."""
    from xdio_bench.data.export import export_minari

    ids = export_minari(out, domain, progress=lambda dataset_id: console.print(dataset_id, highlight=False))
    console.print(f"{len(ids)} Minari datasets under {out} (load with MINARI_DATASETS_PATH={out})")


def _log(msg: str) -> None:
    import time

    console.print(time.strftime("%H:%M:%S"), msg, highlight=False)


@experts_app.command("train")
@user_errors
def experts_train(
    domain: str = typer.Argument(..., help="a PPO policy (Ant4, Ant6, HalfCheetah, HalfCheetah-routes) or a domain"),
    total_steps: int | None = typer.Option(
        None, "--total-steps", "--steps", help="RL steps in all (default: the policy's experts.training.TRAINING)"
    ),
    seed: int = 0,
    out: Path | None = typer.Option(None, help="run folder (default runs/DOMAIN)"),
    resume: bool = typer.Option(True, help="resume from OUT's checkpoint (--no-resume starts afresh)"),
    shaping: list[str] | None = typer.Option(
        None, "--shaping", metavar="KEY=VALUE", help="override a training-reward shaping weight from now on"
    ),
    quick_episodes: int = typer.Option(5, help="episodes per task of each candidate's quick evaluation"),
    candidates: int = typer.Option(2, help="candidates evaluated in full at the end"),
) -> None:
    """Train (resuming) a legged body's PPO expert (the arms' analytic controller needs none), or
    a body's policy on routes (HalfCheetah-routes)."""
    from xdio_bench.tasks import DOMAINS

    if domain in DOMAINS and DOMAINS[domain].expert.kind == "analytic":
        from xdio_bench.experts.arm import ArmExpert

        console.print(
            f"{domain}: the expert is the analytic IK + PD controller {ArmExpert().expert_id}; "
            "nothing to train. `xdio-bench experts evaluate` measures it."
        )
        return
    from xdio_bench.experts.training import parse_shaping, train

    train(
        domain,
        out_dir=out,
        total_steps=total_steps,
        seed=seed,
        resume=resume,
        shaping=parse_shaping(shaping or []) or None,
        quick_episodes=quick_episodes,
        final_candidates=candidates,
        log=_log,
    )


@experts_app.command("snapshot")
@user_errors
def experts_snapshot(
    domain: str, out: Path | None = typer.Option(None, help="run folder (default runs/DOMAIN)")
) -> None:
    """Export an unfinished training run's latest checkpoint as a quick-evaluated candidate."""
    from xdio_bench.experts.training import snapshot

    snapshot(domain, out, log=_log)


@experts_app.command("select")
@user_errors
def experts_select(
    domain: str,
    out: Path | None = typer.Option(None, help="run folder (default runs/DOMAIN)"),
    candidates: int = typer.Option(2, help="best candidates evaluated in full"),
    install: bool = typer.Option(True, help="copy the winner into the package's weights"),
) -> None:
    """Evaluate a run's best candidates in full, then the winner on the bar's episodes; install it."""
    from xdio_bench.experts.training import select

    select(domain, out, candidates, install=install, log=_log)


@experts_app.command("evaluate")
@user_errors
def experts_evaluate(
    domain: str,
    episodes: int = typer.Option(100, help="seeded episodes per task"),
    noise: float = typer.Option(0.0, help="action noise std (demos use 0.1)"),
    random: bool = typer.Option(False, "--random", help="the uniform random policy instead"),
    safety_filter: bool = typer.Option(
        True, help="a locomotion expert's safety filter (Ant6); --no-safety-filter measures its policy alone"
    ),
    task: list[str] | None = typer.Option(None, "--task", help="only this domain task (repeatable), e.g. overshoot-45"),
    out: Path | None = typer.Option(None, help="write the table as JSON"),
) -> None:
    """Success rate, mean return and steps to goal of a domain's expert on each of its tasks."""
    from xdio_bench._io import atomic_write_json
    from xdio_bench.experts import evaluate_expert, safety_filter_id
    from xdio_bench.tasks import get_domain

    unknown = sorted(set(task or ()) - set(get_domain(domain).tasks))
    if unknown:
        raise UserError(f"--task {unknown[0]}: not a task of {domain}; valid: {', '.join(get_domain(domain).tasks)}")
    table = evaluate_expert(domain, episodes, noise, tasks=task, random=random, safety_filter=safety_filter)
    who = "random policy" if random else f"expert, noise {noise}" + ("" if safety_filter else ", no safety filter")
    view = Table(title=f"{domain} {who}, {episodes} episodes per task")
    for col in ("task", "success", "mean return", "steps to goal"):
        view.add_column(col)
    for task, row in table.items():
        view.add_row(
            task, f"{row['success_rate']:.0%}", f"{row['mean_return']:.2f}", f"{row['mean_steps_to_goal']:.1f}"
        )
    console.print(view)
    if out:
        guard = safety_filter_id(domain) if safety_filter and not random else None
        atomic_write_json(
            out,
            {
                "domain": domain,
                "policy": "random" if random else "expert",
                "noise_std": noise,
                "safety_filter": guard,
                "tasks": table,
            },
        )


def main() -> None:  # pragma: no cover
    app()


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
    from xdio_bench.data.store import installed_hashes
    from xdio_bench.evaluation.bco import task_config
    from xdio_bench.evaluation.diagnose import (
        DISTORTIONS,
        check_distortion,
        profile_dataset_keys,
        profile_rows,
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
    done: dict = {}
    if target.exists():  # resume: keep the distortions a profile of the same setting holds
        from xdio_bench._io import read_json

        try:
            held = read_json(target, strict=True)
        except (OSError, ValueError) as e:
            raise UserError(f"{target}: not a readable tolerance profile ({e}); pass another --out") from None
        if not isinstance(held, dict) or not isinstance(held.get("distortions"), dict):
            raise UserError(f"{target}: not a tolerance profile (no distortions); pass another --out")
        as_stored = json.loads(json.dumps(config.to_dict()))  # tuples read back as lists
        same = (held.get("task"), held.get("seed"), held.get("config")) == (the_task.env_id, seed, as_stored)
        if not same or (split and held.get("splits") != list(split)):
            raise UserError(f"{target}: holds a profile of another setting; pass another --out")
        installed = installed_hashes()
        if held.get("dataset_hashes") != {k: installed.get(k) for k in sorted(profile_dataset_keys(the_task, seed))}:
            raise UserError(
                f"{target}: was made on other datasets than this data root's (or before profiles "
                "recorded theirs); pass another --out"
            )
        done, split = held["distortions"], held["splits"]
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


@app.command("merge")
@user_errors
def merge(
    parts: list[Path] = typer.Argument(..., help="results files of one method and settings"),
    out: Path = typer.Option(..., help="the merged results file"),
    later_wins: bool = typer.Option(
        False, help="a (task, seed) held by several files: keep the last file's run instead of refusing"
    ),
    drop_stale: bool = typer.Option(
        False,
        help="leave out runs built from a dataset file that "
        "has been rebuilt since (they cannot stand on the "
        "leaderboard; rerun them)",
    ),
) -> None:
    """Deprecated: `sweep` writes a run store that any number of processes share, and `collect`
    builds the results files from it. Merges results files of one method and settings into one."""
    from xdio_bench.data.store import installed_hashes
    from xdio_bench.evaluation import results as results_io

    err_console.print(
        "[yellow]deprecated:[/] parallel sweeps share a run store (`sweep --store`); "
        "`collect` builds the results files from it (docs/sweeps.md)",
        highlight=False,
    )
    try:
        merged = results_io.merge_results(parts, later_wins, installed_hashes() if drop_stale else None)
    except results_io.ResultsError as e:
        raise UserError(str(e)) from None
    results_io.atomic_write_json(out, merged, strict=True)
    console.print(f"{len(merged['runs'])} runs from {len(parts)} files: {out}")
    if merged.get("dropped_stale"):
        runs = ", ".join(f"{r['task']} seed {r['seed']}" for r in merged["dropped_stale"])
        err_console.print(
            f"left out {len(merged['dropped_stale'])} stale run(s), built from since-rebuilt data: {runs}"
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
    from rich.table import Table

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


# The experiment commands (sweep, suites, collect, store-import, report) register themselves on `app`.
import xdio_bench.cli_experiments  # noqa: E402,F401

if __name__ == "__main__":
    app()
