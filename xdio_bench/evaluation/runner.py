"""``xdio-bench eval`` as a library call: one method on tasks x seeds into one results file.

:func:`plan_evaluation` resolves what to run (resuming the finished runs of an existing file,
rerunning the stale ones); :func:`run_evaluation` runs it, writing the file after every run so
that a killed evaluation keeps what it finished. The CLI only prints what the callbacks report.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from xdio_bench.data.store import available_tasks, installed_hashes
from xdio_bench.evaluation import results as results_io
from xdio_bench.evaluation.anonymity import DEFAULT_PROTOCOL, file_suffix, protocol_setting
from xdio_bench.evaluation.bco import BCOConfig, check_overrides, task_config
from xdio_bench.evaluation.config import check_option
from xdio_bench.evaluation.protocol import RunResult, run
from xdio_bench.methods import CorrespondenceMethod, resolve_method
from xdio_bench.tasks import CrossDomainTask, get_task


@dataclass
class EvaluationPlan:
    method: CorrespondenceMethod
    tasks: list[CrossDomainTask]
    configs: dict[str, BCOConfig]  # task name -> its BCO configuration
    num_demos: int | None
    num_proxy: int | None
    out: Path
    results: dict[str, Any]  # the results file's content, updated as runs finish
    todo: list[tuple[CrossDomainTask, int]]  # (task, seed) still to run, in order
    notes: list[str] = field(default_factory=list)  # what resuming decided, for the user
    protocol: str = DEFAULT_PROTOCOL  # what the method is handed (evaluation.anonymity)

    @property
    def units(self) -> int:
        """(run, inference task) pairs to do: what a progress bar counts."""
        return sum(len(t.inference_splits) for t, _ in self.todo)

    def failed(self) -> list[dict[str, Any]]:
        ids = {t.env_id for t in self.tasks}
        return [r for r in self.results["runs"] if r["status"] == "failed" and r["task"] in ids]


def plan_evaluation(
    method: str,
    tasks: list[str] | None = None,
    *,
    seeds: int = 5,
    seed_start: int = 0,
    num_demos: int | None = None,
    num_proxy: int | None = None,
    alpha: int = 0,
    out: Path | None = None,
    resume: bool = True,
    overrides: dict[str, Any] | None = None,
    protocol: str = DEFAULT_PROTOCOL,
) -> EvaluationPlan:
    """What ``eval`` will run: ``method`` (a name :func:`resolve_method` takes) on ``tasks``
    (default: every task whose data is present) x seeds ``seed_start ..``, into ``out`` (default
    ``results/<method slug>.json``). An ``out`` holding another method, method spec or settings
    is refused. Every option is checked before anything runs or is written."""
    check_option("--seeds", seeds, 1)
    check_option("--seed-start", seed_start, 0)
    check_option("--alpha", alpha, 0)
    overrides = check_overrides(overrides or {}, "overrides")
    entry = resolve_method(method)
    chosen = [get_task(t) for t in tasks] if tasks else available_tasks()
    configs = {t.key: task_config(t, **{"alpha_iterations": alpha, **overrides}) for t in chosen}
    settings = results_io.normalise(
        {
            "num_demos": num_demos,
            "num_proxy": num_proxy,
            "alpha_iterations": alpha,
            "overrides": overrides,
            **protocol_setting(protocol),
        }
    )
    out = out or Path("results") / f"{results_io.safe_name(entry.name)}{file_suffix(protocol)}.json"

    if out.exists():
        results = results_io.load_results(out)
        held_name, held_spec, held_settings = results_io.setting_of(results)
        if (held_name, held_settings) != (entry.name, settings):
            raise ValueError(
                f"{out} holds results of another configuration ({held_name}, {held_settings}); "
                "pass another --out or delete it"
            )
        if held_spec != method:  # one name, other code: its seeds would be filed under the other's spec
            raise ValueError(
                f"{out} holds results of method spec {held_spec!r}, not {method!r} (both named "
                f"{entry.name!r}); pass another --out or delete it"
            )
        results["config"]["settings"] = settings
    else:
        results = results_io.new_results(entry.name, method, {"settings": settings, "bco": {}})
    for t in chosen:
        results["config"]["bco"][t.env_id] = configs[t.key].to_dict()

    notes = []
    done = results_io.finished(results, installed_hashes())
    stale = {(r["task"], r["seed"]) for r in results["runs"] if r["status"] == "ok"} - done
    if stale:
        notes.append(f"{len(stale)} run(s) in {out} were built from datasets since rebuilt; rerunning them")
    seed_range = range(seed_start, seed_start + seeds)
    wanted = {(t.env_id, s) for t in chosen for s in seed_range}
    if not resume:
        # --no-resume reruns what was asked for; the file's other runs are kept, and said so
        redo, kept = len(done & wanted), len({(r["task"], r["seed"]) for r in results["runs"]} - wanted)
        if redo or kept:
            notes.append(
                f"--no-resume: rerunning {redo} finished run(s) in {out}; keeping its "
                f"{kept} run(s) of other tasks or seeds"
            )
        done = set()
    todo = [(t, s) for t in chosen for s in seed_range if (t.env_id, s) not in done]
    return EvaluationPlan(entry, chosen, configs, num_demos, num_proxy, out, results, todo, notes, protocol)


def run_evaluation(
    plan: EvaluationPlan,
    *,
    on_run_start: Callable[[CrossDomainTask, int], None] | None = None,
    on_inference_done: Callable[[str], None] | None = None,
    on_run_done: Callable[[CrossDomainTask, RunResult], None] | None = None,
) -> dict[str, Any]:
    """Run the plan's (task, seed) runs in order, writing ``plan.out`` after each; return the
    results (every run of the file, this plan's and the ones it kept)."""
    for t, s in plan.todo:
        if on_run_start:
            on_run_start(t, s)
        result = run(
            plan.method,
            t,
            s,
            num_proxy=plan.num_proxy,
            num_demos=plan.num_demos,
            config=plan.configs[t.key],
            on_inference_done=on_inference_done,
            protocol=plan.protocol,
        )
        if on_run_done:
            on_run_done(t, result)
        results_io.add_run(plan.results, result, plan.out)
    if not plan.todo:
        results_io.add_run(plan.results, None, plan.out)
    return plan.results
