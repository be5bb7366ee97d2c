"""One expert per domain (docs/specification.md §4), behind one small interface.

An expert acts on the *unwrapped* env, so it may read whatever the physics offers; what the
datasets record is the env's observed state. The arms' expert is analytic (:mod:`.arm`), the
legged bodies' a trained PPO policy (:mod:`.locomotion` runs it, :mod:`.training` trains it).
"""

from __future__ import annotations

from collections.abc import Iterable

from xdio_bench.experts.base import DEMO_NOISE_STD, Expert
from xdio_bench.rollout import ActorPolicy, RandomPolicy, evaluate, summarise
from xdio_bench.seeding import EXPERT_EVALUATION_SEED, expert_evaluation_seeds

__all__ = ["DEMO_NOISE_STD", "Expert", "evaluate_expert", "get_expert", "safety_filter_id"]


def get_expert(domain: str, noise_std: float = DEMO_NOISE_STD, safety_filter: bool = True) -> Expert:
    """The expert of ``domain`` (its row's ``ExpertSpec``); ``noise_std`` is its demonstration
    action noise. ``safety_filter=False`` gives a PPO expert's policy without its safety filters,
    to measure what they add."""
    from xdio_bench.tasks import get_domain

    if get_domain(domain).expert.kind == "analytic":
        from xdio_bench.experts.arm import ArmExpert

        return ArmExpert(noise_std=noise_std)
    from xdio_bench.experts.locomotion import get_locomotion_expert

    return get_locomotion_expert(domain, noise_std=noise_std, safety=safety_filter)


def safety_filter_id(domain: str) -> str | None:
    """The id of the safety filter ``domain``'s expert acts through (None: the policy alone)."""
    from xdio_bench.tasks import get_domain

    if get_domain(domain).expert.kind != "ppo":
        return None
    from xdio_bench.experts.locomotion import safety_filter

    guard = safety_filter(domain)
    return guard.filter_id if guard is not None else None


def evaluate_expert(
    domain: str,
    n_episodes: int = 100,
    noise_std: float = 0.0,
    tasks: Iterable[str] | None = None,
    random: bool = False,
    safety_filter: bool = True,
    *,
    expert: Expert | None = None,
    seed_base: int = EXPERT_EVALUATION_SEED,
) -> dict[str, dict[str, float]]:
    """Per task of ``domain``: success rate, mean return and mean steps to goal of its expert
    (``expert``: another one, e.g. a training candidate; ``random``: the uniform random policy)
    over ``n_episodes`` episodes reset with seeds ``seed_base + i``, the noise drawn from the
    same seed."""
    from xdio_bench.tasks import get_domain

    spec = get_domain(domain)
    if expert is None and not random:
        expert = get_expert(domain, noise_std=noise_std, safety_filter=safety_filter)
    table = {}
    for task in tasks or tuple(spec.tasks):
        env = spec.make(task)
        policy = RandomPolicy(env) if random else ActorPolicy(expert, env)
        table[task] = summarise(evaluate(env, policy, expert_evaluation_seeds(n_episodes, seed_base)))
        env.close()
    return table
