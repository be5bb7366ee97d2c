"""Building an :class:`AlignmentProblem` from the fixed datasets (docs/specification.md §5).

Fewer proxy tasks (M) and fewer inference demos (K) are chosen from the seed, so the same
(task, M, K, seed) gives every method the same data.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from xdio_bench.data.store import file_key, load_trajectories
from xdio_bench.methods import AlignmentProblem
from xdio_bench.seeding import SALT_PROXY_SELECTION, stream
from xdio_bench.tasks import CrossDomainTask, get_task


@dataclass(frozen=True)
class HiddenData:
    """What the protocol keeps from the method: the agent's own demos of the inference tasks
    (the self-demo oracle), and the hashes of every file the problem was built from."""

    agent_inference: dict[str, list[np.ndarray]]
    dataset_hashes: dict[str, str]


def select(rng: np.random.Generator, n: int, k: int) -> np.ndarray:
    """``k`` of ``n`` indices without replacement, in increasing order."""
    return np.sort(rng.choice(n, size=k, replace=False))


def proxy_split_names(task: CrossDomainTask, seed: int, num_proxy: int | None) -> list[str]:
    """The proxy splits :func:`build_problem` picks for (seed, M): the first draw of its stream."""
    n = len(task.proxy)
    m = n if num_proxy is None else int(num_proxy)
    return [f"proxy-{j}" for j in select(stream(seed, SALT_PROXY_SELECTION), n, m)]


def dataset_keys(task: CrossDomainTask, seed: int, num_proxy: int | None) -> set[str]:
    """The dataset files a (task, seed, M) run reads: both roles' inference files and the chosen
    proxy files (what its ``dataset_hashes`` must name)."""
    splits = [*task.inference_splits, *proxy_split_names(task, seed, num_proxy)]
    return {file_key(d, task.domain_task(s)) for s in splits for d in (task.expert, task.agent)}


def build_problem(
    task: str | CrossDomainTask, *, seed: int, num_proxy: int | None = None, num_demos: int | None = None
) -> tuple[AlignmentProblem, HiddenData]:
    task = get_task(task) if isinstance(task, str) else task
    n_proxy_total = len(task.proxy)
    num_proxy = n_proxy_total if num_proxy is None else int(num_proxy)
    if not 1 <= num_proxy <= n_proxy_total:
        raise ValueError(f"--num-proxy must be in 1..{n_proxy_total} for {task.key}, got {num_proxy}")
    rng = stream(seed, SALT_PROXY_SELECTION)
    proxy_splits = [f"proxy-{j}" for j in select(rng, n_proxy_total, num_proxy)]

    hashes: dict[str, str] = {}

    def load(domain: str, split: str):
        trajectories = load_trajectories(domain, task.domain_task(split))
        hashes[file_key(domain, task.domain_task(split))] = trajectories.sha256
        return trajectories.states

    expert_inference, agent_inference = {}, {}
    for split in task.inference_splits:
        expert, agent = load(task.expert, split), load(task.agent, split)
        total = min(len(expert), len(agent))
        k = total if num_demos is None else int(num_demos)
        if not 1 <= k <= total:
            raise ValueError(f"--num-demos must be in 1..{total} for {task.key}, got {k}")
        # Expert and agent demos are drawn independently: nothing pairs them.
        expert_inference[split] = [expert[i] for i in select(rng, len(expert), k)]
        agent_inference[split] = [agent[i] for i in select(rng, len(agent), k)]
    k_used = len(next(iter(expert_inference.values())))

    problem = AlignmentProblem(
        task=task.env_id,
        expert_structure=task.domain("expert").make().state_structure,
        agent_structure=task.domain("agent").make().state_structure,
        expert_proxy={s: load(task.expert, s) for s in proxy_splits},
        agent_proxy={s: load(task.agent, s) for s in proxy_splits},
        expert_inference=expert_inference,
        num_proxy=num_proxy,
        num_demos=k_used,
        family=task.domain("agent").family,
    )
    return problem, HiddenData(agent_inference, hashes)
