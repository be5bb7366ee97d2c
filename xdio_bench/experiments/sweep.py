"""What ``xdio-bench sweep`` runs, checked before anything runs: a suite narrowed by tasks and
seeds (its methods replaced by ``methods``), or the ad-hoc grid methods × tasks × seeds in one
setting. Every problem a user can hit is a one-line :class:`SuiteError` naming the option."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import ValidationError

from xdio_bench.evaluation.config import check_option
from xdio_bench.experiments.suites import Plan, Setting, SuiteError, plan

AD_HOC_SEEDS = 10  # an ad-hoc grid's seeds when --seeds is not given


def plan_sweep(
    suite: str | Path | None,
    methods: list[str] | None,
    tasks: list[str] | None,
    seeds: int | None = None,
    seed_start: int = 0,
    num_demos: int | None = None,
    num_proxy: int | None = None,
    alpha: int = 0,
    protocol: str = "anonymous",
    overrides: dict[str, Any] | None = None,
) -> Plan:
    """The sweep's plan; every method it names resolves (an unknown one fails here)."""
    from xdio_bench.methods import resolve_method

    check_option("--seed-start", seed_start, 0)
    check_option("--alpha", alpha, 0)
    if seeds is not None:
        check_option("--seeds", seeds, 1)
    seed_list = list(range(seed_start, seed_start + seeds)) if seeds is not None else None
    if suite is not None and seed_start and seeds is None:
        raise SuiteError("--seed-start with --suite needs --seeds (how many from there)")
    if suite is None:
        if not methods:
            raise SuiteError("give --suite NAME (`--suite list` lists them) or --method")
        from xdio_bench.data.store import available_tasks

        tasks = tasks or [t.key for t in available_tasks()]
        seed_list = seed_list or list(range(seed_start, seed_start + AD_HOC_SEEDS))
    try:
        setting = Setting(num_demos=num_demos, num_proxy=num_proxy, alpha_iterations=alpha, protocol=protocol)
    except ValidationError as e:
        options = {"alpha_iterations": "--alpha"}  # the others are named as their fields
        raise SuiteError(
            "; ".join(
                f"{options.get(str(err['loc'][0]), '--' + str(err['loc'][0]).replace('_', '-'))}: {err['msg']}"
                for err in e.errors()
            )
        ) from None
    chosen = plan(suite, methods or None, tasks, seed_list, setting, overrides or {})
    if not chosen.units:
        raise SuiteError("the grid is empty (no group of the suite takes --method, or --task matches none)")
    for name in sorted({u.method for u in chosen.units}):
        resolve_method(name)
    return chosen
