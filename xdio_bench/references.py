"""Reference entries that learn no correspondence (docs/specification.md §6).

They tell which tasks a method must actually learn: where ``identity`` or ``moment-matching``
comes within the headroom margin of the task's ceiling (``ground-truth``:
:mod:`xdio_bench.evaluation.ceilings`), the task does not test correspondence learning. ``shared-parts``
(copy the dimensions both bodies name alike) is the diagnostic for the cross-morphology tasks;
``proxy-replay`` (the agent's own proxy demos, turned by the arena's symmetry onto each expert
demo's start) is the legged tasks' learning-free replay of whole behaviours.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from xdio_bench.envs.base import StateStructure
from xdio_bench.methods import AlignmentProblem, MethodError, StateMap, require_names
from xdio_bench.pace import retime
from xdio_bench.seeding import SALT_RANDOM_MAP, stream


def _require_matching_body(problem: AlignmentProblem, name: str) -> None:
    e, a = problem.expert_structure.body_dim, problem.agent_structure.body_dim
    if e != a:
        raise MethodError(f"{name} needs matching body dimensions; {problem.task or 'the task'} has {e} -> {a}")


def proxy_moments(trajectories: dict[str, list[np.ndarray]], body: slice) -> tuple[np.ndarray, np.ndarray]:
    """Per-dimension mean and std of the body states of all proxy trajectories."""
    states = np.concatenate([t[:, body] for ts in trajectories.values() for t in ts]).astype(np.float64)
    return states.mean(0), np.maximum(states.std(0), 1e-8)


class Identity:
    """ψ(s) = s: right when the two domains report the same state the same way."""

    name = "identity"

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        _require_matching_body(problem, self.name)
        return lambda s: np.asarray(s, dtype=np.float64).copy()


@dataclass
class AffineMap:
    """ψ(s) = (s - μ_E) W / σ_E · σ_A + μ_A, with W = I for moment matching."""

    mean_e: np.ndarray
    std_e: np.ndarray
    mean_a: np.ndarray
    std_a: np.ndarray
    mixing: np.ndarray | None = None

    def __call__(self, body_states: np.ndarray) -> np.ndarray:
        z = (np.asarray(body_states, dtype=np.float64) - self.mean_e) / self.std_e
        if self.mixing is not None:
            z = z @ self.mixing
        return z * self.std_a + self.mean_a


class MomentMatching:
    """Standardise each dimension with the expert's proxy statistics, de-standardise with the
    agent's. No learning: it fixes constant offsets (V-R2R's θ1 − π) and scale differences."""

    name = "moment-matching"

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        _require_matching_body(problem, self.name)
        return AffineMap(*proxy_moments(problem.expert_proxy, problem.expert_structure.body),
                         *proxy_moments(problem.agent_proxy, problem.agent_structure.body))


class SharedParts:
    """Copy each agent body dimension from the expert body dimension of the same name.

    On M-A2A that is the ant's torso pose and velocities and the four legs both bodies have,
    dropping Ant6's two extra legs: the body-level correspondence, read off the state names that
    every :class:`AlignmentProblem` carries. It asks whether a per-state map of the shared parts
    is enough, or whether the task needs a correspondence of behaviour (a six-legged gait is not
    a four-legged one with two legs ignored)."""

    name = "shared-parts"

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        require_names(problem, self.name)
        e, a = problem.expert_structure, problem.agent_structure
        expert_names = list(e.names[e.body])
        missing = [n for n in a.names[a.body] if n not in expert_names]
        if missing:
            raise MethodError(f"{self.name}: {problem.task}'s expert body has no dimension named "
                              f"{', '.join(missing[:3])}{' …' if len(missing) > 3 else ''}")
        index = np.array([expert_names.index(n) for n in a.names[a.body]])
        return lambda s: np.asarray(s, dtype=np.float64)[:, index].copy()


class RandomLinear:
    """A random linear map between the standardised body states (the chance reference): it has
    the agent's proxy moments per dimension but no correspondence beyond chance."""

    name = "random"

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        rng = stream(seed, SALT_RANDOM_MAP)
        e, a = problem.expert_structure.body_dim, problem.agent_structure.body_dim
        mixing = rng.normal(0.0, 1.0 / np.sqrt(e), (e, a))
        return AffineMap(*proxy_moments(problem.expert_proxy, problem.expert_structure.body),
                         *proxy_moments(problem.agent_proxy, problem.agent_structure.body), mixing)


class SelfDemo:
    """The upper bound: the protocol imitates the agent domain's own hidden expert demos through
    the same BCO step. It is not a state map; the evaluation recognises ``oracle = True``."""

    name = "self-demo"
    oracle = True

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        return lambda s: np.asarray(s, dtype=np.float64).copy()


def lookup_map(keys: Sequence[np.ndarray], values: Sequence[np.ndarray]) -> StateMap:
    """The state map that returns, for each state, the value row of its nearest key row (one
    nearest neighbour, scikit-learn): exact on the states it was built from. ``keys[i]`` and
    ``values[i]`` are arrays with one row per state."""
    from sklearn.neighbors import KNeighborsRegressor

    table = KNeighborsRegressor(n_neighbors=1).fit(np.concatenate(keys), np.concatenate(values))
    return lambda body_states: table.predict(np.asarray(body_states, dtype=np.float64))


def replay_map(problem: AlignmentProblem,
               agent_demo_for: Callable[[str, int, np.ndarray], np.ndarray]) -> StateMap:
    """The lookup map (:func:`lookup_map`) that hands BCO, for expert inference demo i of each
    split, the agent demo ``agent_demo_for(split, i, demo)`` (full states) stretched to the
    expert demo's length: a state map keeps the expert's time course."""
    e, a = problem.expert_structure, problem.agent_structure
    keys, values = [], []
    for split, demos in problem.expert_inference.items():
        for i, demo in enumerate(demos):
            agent = np.asarray(agent_demo_for(split, i, demo), dtype=np.float64)
            keys.append(np.asarray(demo[:, e.body], dtype=np.float64))
            values.append(retime(agent, (len(demo) - 1) / (len(agent) - 1), a)[:, a.body])
    return lookup_map(keys, values)


def start_bearing(state: np.ndarray, structure: StateStructure) -> float | None:
    """The bearing (rad) of the torso from the goal in a full ``state``; None for a body whose
    state has no torso position in the plane (an arm, the cheetah's track coordinate)."""
    names = list(structure.names)
    if "torso_x" not in names or "torso_y" not in names:
        return None
    goal = state[structure.goal]
    return math.atan2(state[names.index("torso_y")] - goal[1], state[names.index("torso_x")] - goal[0])


class ProxyReplay:
    """Hand BCO the agent's *own* proxy demos instead of a mapped expert: for expert inference
    demo i, pooled agent proxy demo i (cycling through them), turned about the goal by the
    arena's rotational symmetry from its start's bearing to the expert demo's, and stretched to
    the expert demo's length (a state map keeps the expert's time course).

    It learns nothing and reads no hidden data: it uses the expert demos only to tell where each
    starts, and the agent env only for the symmetry (``env.rotate_states``). Where the inference
    tasks are rigid images of proxy tasks it solves them (the v0 legs: docs/headroom.md); a task
    that tests correspondence must leave it far below its ceiling. It looks each expert state up
    in the demos it was built from (:func:`lookup_map`), so it maps those demos, not states in
    general: it is a reference, not a method to learn from."""

    name = "proxy-replay"

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        from xdio_bench.tasks import get_task

        task = get_task(require_names(problem, self.name))
        if task.domain("agent").family != "locomotion":
            raise MethodError(f"{self.name}: {problem.task} is not a legged task (nothing to replay)")
        env = task.domain("agent").make().unwrapped
        e, a = problem.expert_structure, problem.agent_structure
        pooled = [np.asarray(d, dtype=np.float64) for split in problem.agent_proxy for d in problem.agent_proxy[split]]

        def turned_proxy_demo(split: str, i: int, demo: np.ndarray) -> np.ndarray:
            replay = pooled[i % len(pooled)]
            expert_bearing, agent_bearing = start_bearing(demo[0], e), start_bearing(replay[0], a)
            if expert_bearing is None or agent_bearing is None:
                return replay
            return env.rotate_states(replay, expert_bearing - agent_bearing)

        state_map = replay_map(problem, turned_proxy_demo)
        env.close()
        return state_map
