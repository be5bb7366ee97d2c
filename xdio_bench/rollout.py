"""Running episodes: the one loop behind dataset generation, exploration and every evaluation.

:func:`run_episode` runs one seeded episode; :func:`evaluate` runs one per seed and is what the
experts' bars, the reference returns and BCO's evaluation call. A policy is either a plain
``obs -> action`` callable (deterministic, the same on every episode) or an
:class:`EpisodePolicy`, which makes a fresh callable per episode from that episode's seed (the
noisy experts and the random policy draw their noise from it), so episode i's actions depend on
its seed alone.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

Act = Callable[[np.ndarray], np.ndarray]


@dataclass
class Episode:
    states: np.ndarray  # (T + 1, state_dim): every state, the reset state and the last included
    actions: np.ndarray  # (T, action_dim): the actions as applied (clipped to the action space)
    rewards: np.ndarray  # (T,)
    success: bool  # terminated at the goal (rather than truncated or fallen)

    @property
    def episode_return(self) -> float:
        return float(self.rewards.sum())

    @property
    def length(self) -> int:
        return len(self.actions)


@runtime_checkable
class EpisodePolicy(Protocol):
    """A policy whose actions depend on the episode: ``for_episode(seed)`` gives its callable."""

    def for_episode(self, seed: int) -> Act: ...


Policy = Act | EpisodePolicy


def run_episode(env, policy: Act, seed: int) -> Episode:
    """One episode of ``policy`` (state -> action) in ``env`` reset with ``seed``."""
    obs, _ = env.reset(seed=int(seed))
    low, high = env.action_space.low, env.action_space.high
    states, actions, rewards = [obs], [], []
    success = False
    while True:
        action = np.clip(np.asarray(policy(obs), dtype=np.float64), low, high)
        obs, reward, terminated, truncated, info = env.step(action)
        states.append(obs)
        actions.append(action)
        rewards.append(reward)
        if terminated or truncated:
            success = bool(info.get("is_success", False))
            break
    return Episode(np.asarray(states), np.asarray(actions), np.asarray(rewards, dtype=np.float64), success)


def evaluate(env, policy: Policy, seeds: Iterable[int]) -> list[Episode]:
    """One episode of ``policy`` per seed, in order, each reset with its seed."""
    episodes = []
    for seed in seeds:
        act = policy.for_episode(int(seed)) if isinstance(policy, EpisodePolicy) else policy
        episodes.append(run_episode(env, act, seed))
    return episodes


def summarise(episodes: list[Episode]) -> dict[str, float]:
    """Success rate, mean return and mean steps to goal (over the successes; NaN if none)."""
    steps = [e.length for e in episodes if e.success]
    return {
        "success_rate": float(np.mean([e.success for e in episodes])),
        "mean_return": float(np.mean([e.episode_return for e in episodes])),
        "mean_steps_to_goal": float(np.mean(steps)) if steps else float("nan"),
        "n_episodes": len(episodes),
    }


def random_policy(env, seed: int) -> Act:
    """Uniform random actions from a generator seeded with ``seed`` (independent of the env's)."""
    rng = np.random.default_rng(seed)
    low, high = env.action_space.low.astype(np.float64), env.action_space.high.astype(np.float64)
    return lambda obs: rng.uniform(low, high)


@dataclass
class RandomPolicy:
    """The uniform random policy of ``env``, its generator seeded by each episode's seed."""

    env: Any

    def for_episode(self, seed: int) -> Act:
        return random_policy(self.env, seed)


@dataclass
class ActorPolicy:
    """An actor (``act(unwrapped_env, rng) -> action``: an expert) acting on ``env``'s physics,
    its action noise drawn from a generator seeded by each episode's seed."""

    actor: Any
    env: Any

    def for_episode(self, seed: int) -> Act:
        rng, unwrapped = np.random.default_rng(seed), self.env.unwrapped
        return lambda obs: self.actor.act(unwrapped, rng)
