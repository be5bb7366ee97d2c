"""The imitation step every method shares: behavioural cloning from observation (BCO).

Torabi et al. 2018: learn an inverse dynamics model I_A(s, s') -> a from the agent's own seeded
random exploration, label the (mapped) state-only demonstrations with it, and fit a policy to the
labelled pairs by behavioural cloning. BCO(α) optionally alternates: run the policy, add what it
saw to the inverse model's data, relabel, refit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, fields, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from xdio_bench.families import get_family
from xdio_bench.regression import MLP, fit_regression
from xdio_bench.rollout import Episode, evaluate, random_policy, run_episode
from xdio_bench.seeding import (
    BCO_EXPLORATION_SEED as EXPLORATION_SEED,  # explore()'s episode i of seed s: 4e6 + 10 000 s + i
)
from xdio_bench.seeding import (
    SALT_BCO_ALPHA_NOISE,
    bco_alpha_seed,
    bco_evaluation_seeds,
)


@dataclass(frozen=True)
class BCOConfig:
    """Hyperparameters of the imitation step, the same for every method; the defaults are the
    arms' (the paper's network sizes), the legged bodies' differ (``families.FAMILIES``). Why the
    learning rate is 1e-3 and not the paper's 1e-4, and what that was measured to change:
    docs/protocol.md."""

    exploration_steps: int = 50_000
    inverse_hidden: tuple[int, ...] = (100, 100)
    policy_hidden: tuple[int, ...] = (64, 64)
    learning_rate: float = 1e-3
    inverse_steps: int = 6_000
    policy_steps: int = 4_000
    batch_size: int = 256
    eval_episodes: int = 50
    alpha_iterations: int = 0  # BCO(α): post-demonstration rounds (0: plain BCO)
    alpha_steps: int = 10_000  # policy steps collected per round
    alpha_noise: float = 0.1  # action noise while collecting them
    # Walk mapped demos at the agent's pace: resample them in time by the ratio of the two
    # domains' proxy demo lengths before BC (docs/protocol.md, "Pace"). An option no task turns
    # on: measured on M-A2A-v1, it did not raise the ceiling.
    match_pace: bool = False

    def __post_init__(self) -> None:
        # Every way of making a config (task_config, dataclasses.replace, a recorded one read
        # back) goes through here, so no run starts from a value its fit would choke on late or,
        # worse, run with (a negative step count trains nothing and is scored all the same).
        for f in fields(self):
            value = getattr(self, f.name)
            problem = SETTING_RULES[f.name](value)
            if problem:
                raise ValueError(f"BCOConfig.{f.name}: {problem}")
            if isinstance(value, list):  # the layer widths, read back from JSON
                object.__setattr__(self, f.name, tuple(value))

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        if not self.match_pace:  # results written before the setting existed record none
            del out["match_pace"]
        return out


# -- what each setting may hold ---------------------------------------------------------------
# One rule per BCOConfig field, written once: BCOConfig itself, `--config` files, a suite's
# `bco:` and the leaderboard's recomputation of an entry's configuration all check with these.
# A rule returns what is wrong with a value, or None.


def integer_problem(value: Any, minimum: int) -> str | None:
    """What is wrong with ``value`` as an integer >= ``minimum`` (a bool or a float never is one)."""
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        return f"must be an integer >= {minimum}, got {value!r}"
    return None


def _count(minimum: int) -> Callable[[Any], str | None]:
    return lambda value: integer_problem(value, minimum)


def _widths(value: Any) -> str | None:
    if not isinstance(value, (list, tuple)) or any(integer_problem(w, 1) for w in value):
        return f"must be a list of layer widths, each an integer >= 1, got {value!r}"
    return None


def _number(low: float, *, above: bool) -> Callable[[Any], str | None]:
    def rule(value: Any) -> str | None:
        real = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
        if real and (value > low if above else value >= low):
            return None
        problem = f"must be a finite number {'>' if above else '>='} {low:g}, got {value!r}"
        try:
            if isinstance(value, str) and math.isfinite(float(value)):
                # YAML 1.1 reads 1e-3 (no dot) as text: the likely cause, so say it
                problem += " (YAML reads 1e-3 as text; write 0.001 or 1.0e-3)"
        except ValueError:
            pass
        return problem

    return rule


def _flag(value: Any) -> str | None:
    return None if isinstance(value, bool) else f"must be true or false, got {value!r}"


SETTING_RULES: Mapping[str, Callable[[Any], str | None]] = MappingProxyType(
    {
        "exploration_steps": _count(1),
        "inverse_hidden": _widths,
        "policy_hidden": _widths,
        "learning_rate": _number(0.0, above=True),
        "inverse_steps": _count(1),
        "policy_steps": _count(1),
        "batch_size": _count(1),
        "eval_episodes": _count(1),
        "alpha_iterations": _count(0),
        "alpha_steps": _count(1),
        "alpha_noise": _number(0.0, above=False),
        "match_pace": _flag,
    }
)


def check_overrides(overrides: Any, where: str = "") -> dict[str, Any]:
    """``overrides`` (BCO settings by field name) checked against :data:`SETTING_RULES`: every
    key a field of BCOConfig, every value of its type and in its range. The first problem is a
    one-line ValueError naming ``where`` (a file, a field of a suite) and the key; lists come
    back as tuples (the config's own type). Run before any work, so a bad value never gets as
    far as a fit."""
    at = f"{where}: " if where else ""
    if not isinstance(overrides, Mapping):
        raise ValueError(
            f"{at}BCO overrides are a mapping of setting: value, got {type(overrides).__name__} {overrides!r}"
        )
    names = [f.name for f in fields(BCOConfig)]
    unknown = [k for k in overrides if k not in names]
    if unknown:
        raise ValueError(f"{at}unknown BCO settings {unknown}; valid: {', '.join(names)}")
    for key, value in overrides.items():
        problem = SETTING_RULES[key](value)
        if problem:
            raise ValueError(f"{at}{key}: {problem}")
    return {k: tuple(v) if isinstance(v, list) else v for k, v in overrides.items()}


def default_config(family: str) -> BCOConfig:
    """The protocol's BCO settings for an agent of ``family`` (:data:`xdio_bench.families.FAMILIES`)."""
    return BCOConfig(**get_family(family).bco)


def task_config(task: Any, **settings: Any) -> BCOConfig:
    """The protocol's BCO settings on ``task``: its agent family's, then ``settings`` (BCO(α),
    a run's overrides), checked (:func:`check_overrides`)."""
    return replace(default_config(task.domain("agent").family), **check_overrides(settings, "BCO settings"))


@dataclass
class Transitions:
    """(s, a, s') triples of the agent's body states; the inverse model's training data."""

    states: np.ndarray
    actions: np.ndarray
    next_states: np.ndarray

    @classmethod
    def from_episodes(cls, episodes: list[Episode], body: slice) -> Transitions:
        return cls(
            np.concatenate([e.states[:-1, body] for e in episodes]),
            np.concatenate([e.actions for e in episodes]),
            np.concatenate([e.states[1:, body] for e in episodes]),
        )

    def __add__(self, other: Transitions) -> Transitions:
        return Transitions(
            *(
                np.concatenate([a, b])
                for a, b in zip(
                    (self.states, self.actions, self.next_states), (other.states, other.actions, other.next_states)
                )
            )
        )


def inverse_features(states: np.ndarray, next_states: np.ndarray, invariant: Sequence[int] = ()) -> np.ndarray:
    """Input of I_A: the body state without its ``invariant`` dims, and its change over one step."""
    keep = np.setdiff1d(np.arange(states.shape[1]), np.asarray(invariant, dtype=int))
    return np.concatenate([states[:, keep], next_states - states], axis=1)


def explore(env, n_steps: int, seed: int) -> list[Episode]:
    """Seeded uniform-random episodes in the agent domain, ``n_steps`` transitions in all."""
    episodes, total, i = [], 0, 0
    while total < n_steps:
        s = EXPLORATION_SEED + 10_000 * seed + i
        episodes.append(run_episode(env, random_policy(env, s), s))
        total += episodes[-1].length
        i += 1
    return episodes


@dataclass
class InverseModel:
    model: MLP
    data: Transitions | None  # None: loaded from a store without its data (see ``transitions``)
    low: np.ndarray
    high: np.ndarray
    invariant: tuple[int, ...] = ()
    # Recomputes ``data`` (the seeded exploration, deterministic) for a model loaded without it.
    explore_again: Callable[[], Transitions] | None = field(default=None, repr=False)

    def transitions(self) -> Transitions:
        """The exploration data the model was fitted on (BCO(α) extends them)."""
        if self.data is None:
            if self.explore_again is None:
                raise ValueError("this inverse model has neither its data nor a way to explore again")
            self.data = self.explore_again()
        return self.data

    def label(self, states: np.ndarray, next_states: np.ndarray) -> np.ndarray:
        actions = self.model.numpy_forward(inverse_features(states, next_states, self.invariant))
        return np.clip(actions, self.low, self.high)


def fit_inverse_model(data: Transitions, env, config: BCOConfig, rng: np.random.Generator) -> InverseModel:
    invariant = tuple(env.unwrapped.state_structure.invariant)
    model = fit_regression(
        inverse_features(data.states, data.next_states, invariant),
        data.actions,
        config.inverse_hidden,
        config.inverse_steps,
        config.learning_rate,
        config.batch_size,
        rng,
    )
    return InverseModel(model, data, env.action_space.low, env.action_space.high, invariant)


@dataclass
class Policy:
    model: MLP
    low: np.ndarray
    high: np.ndarray

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        # The policy's output is clipped to the action space (docs/specification.md §6).
        return np.clip(self.model.numpy_forward(obs[None])[0], self.low, self.high)


def behavioural_cloning(
    demos: list[np.ndarray], inverse: InverseModel, body: slice, config: BCOConfig, rng: np.random.Generator
) -> Policy:
    """Label each demo transition with I_A and regress the policy s -> a on the full state."""
    states = np.concatenate([d[:-1] for d in demos]).astype(np.float64)
    next_states = np.concatenate([d[1:] for d in demos]).astype(np.float64)
    actions = inverse.label(states[:, body], next_states[:, body])
    model = fit_regression(
        states, actions, config.policy_hidden, config.policy_steps, config.learning_rate, config.batch_size, rng
    )
    return Policy(model, inverse.low, inverse.high)


def evaluate_policy(env, policy, n_episodes: int, seed: int) -> list[Episode]:
    """The run's scored episodes: ``n_episodes`` of the deterministic ``policy`` (its seed's band)."""
    return evaluate(env, policy, bco_evaluation_seeds(seed, n_episodes))


def bco(
    env,
    demos: list[np.ndarray],
    inverse: InverseModel,
    body: slice,
    config: BCOConfig,
    seed: int,
    rng: np.random.Generator,
) -> tuple[Policy, InverseModel]:
    """BCO, or BCO(α) with ``config.alpha_iterations`` post-demonstration rounds."""
    policy = behavioural_cloning(demos, inverse, body, config, rng)
    for round_ in range(config.alpha_iterations):
        noise = np.random.default_rng([seed, round_, SALT_BCO_ALPHA_NOISE])

        def noisy(obs, policy=policy, noise=noise, inverse=inverse):
            return policy(obs) + noise.normal(0.0, config.alpha_noise, inverse.low.shape)

        episodes, total, i = [], 0, 0
        while total < config.alpha_steps:
            episodes.append(run_episode(env, noisy, bco_alpha_seed(seed, round_, i)))
            total += episodes[-1].length
            i += 1
        inverse = fit_inverse_model(inverse.transitions() + Transitions.from_episodes(episodes, body), env, config, rng)
        policy = behavioural_cloning(demos, inverse, body, config, rng)
    return policy, inverse
