"""One expert per domain (SPEC §4), behind one small interface.

An expert acts on the *unwrapped* env, so it may read whatever the physics offers (the SPEC lets
it observe whatever helps); what the datasets record is the env's §2 state.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

# Gaussian action noise of the demonstrators (before clipping): small, so that demonstrations of
# one task differ from each other while staying successful.
DEMO_NOISE_STD = 0.1


class Expert(Protocol):
    expert_id: str

    def act(self, env: Any, rng: np.random.Generator | None = None) -> np.ndarray: ...


def get_expert(domain: str, noise_std: float = DEMO_NOISE_STD, safety_filter: bool = True) -> Expert:
    """The expert of ``domain``; ``noise_std`` is its demonstration action noise.
    ``safety_filter=False`` gives a locomotion expert's policy without its domain's safety filter
    (``locomotion.SAFETY_FILTERS``), to measure what the filter adds."""
    from xdio_bench.tasks import get_domain

    family = get_domain(domain).family
    if family == "reacher":
        from xdio_bench.experts.arm import ArmExpert

        return ArmExpert(noise_std=noise_std)
    from xdio_bench.experts import locomotion  # noqa: F401  (added by the locomotion family)

    return locomotion.get_locomotion_expert(domain, noise_std=noise_std, safety=safety_filter)


def safety_filter_id(domain: str) -> str | None:
    """The id of the safety filter ``domain``'s expert acts through (None: the policy alone)."""
    from xdio_bench.tasks import get_domain

    if get_domain(domain).family == "reacher":
        return None
    from xdio_bench.experts.locomotion import SAFETY_FILTERS

    return SAFETY_FILTERS[domain].filter_id if domain in SAFETY_FILTERS else None


EVAL_SEED = 2_000_000  # expert evaluation episodes are reset with seeds 2_000_000 + i


def evaluate_expert(domain: str, n_episodes: int = 100, noise_std: float = 0.0,
                    tasks: list[str] | None = None, random: bool = False,
                    safety_filter: bool = True) -> dict[str, dict[str, float]]:
    """Success rate, mean return and mean steps to goal of ``domain``'s expert (or, with
    ``random``, of the uniform random policy) on each task, over ``n_episodes`` seeded episodes."""
    from xdio_bench.rollout import random_policy, run_episode
    from xdio_bench.tasks import get_domain

    spec = get_domain(domain)
    expert = None if random else get_expert(domain, noise_std=noise_std, safety_filter=safety_filter)
    table = {}
    for task in tasks or list(spec.tasks):
        env = spec.make(task)
        episodes = []
        for i in range(n_episodes):
            rng = np.random.default_rng(EVAL_SEED + i)
            policy = (random_policy(env, EVAL_SEED + i) if expert is None
                      else lambda obs, rng=rng: expert.act(env.unwrapped, rng))
            episodes.append(run_episode(env, policy, EVAL_SEED + i))
        env.close()
        wins = [e for e in episodes if e.success]
        table[task] = {
            "success_rate": len(wins) / n_episodes,
            "mean_return": float(np.mean([e.episode_return for e in episodes])),
            "mean_steps_to_goal": float(np.mean([e.length for e in wins])) if wins else float("nan"),
            "n_episodes": n_episodes,
        }
    return table
