"""The ``xdio-bench data`` and ``xdio-bench experts`` subcommands: verify, describe, rebuild and
export the fixed datasets; train, snapshot, select and evaluate the legged experts. Thin typer
wrappers over :mod:`xdio_bench.data` and :mod:`xdio_bench.experts`; registered on the app by
``xdio_bench.cli``."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.table import Table

from xdio_bench.cli_base import (
    UserError,
    console,
    data_app,
    err_console,
    experts_app,
    user_errors,
)
from xdio_bench.tasks import expert_policies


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
    domain: str = typer.Argument(..., help=f"a PPO policy ({', '.join(expert_policies())}) or a domain"),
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
