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
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from xdio_bench.envs.base import StateStructure
from xdio_bench.methods import AlignmentProblem, MethodError, StateMap, require_names
from xdio_bench.pace import retime
from xdio_bench.seeding import SALT_RANDOM_MAP, stream


def _require_matching_body(problem: AlignmentProblem, name: str) -> None:
    e, a = problem.expert_structure.body_dim, problem.agent_structure.body_dim
    if e != a:
        raise MethodError(f"{name} needs matching body dimensions; {problem.task or 'the task'} has {e} -> {a}")


def proxy_states(trajectories: dict[str, list[np.ndarray]], body: slice) -> np.ndarray:
    """The body states of all proxy trajectories, stacked (float64)."""
    return np.concatenate([t[:, body] for ts in trajectories.values() for t in ts]).astype(np.float64)


def moments(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-column mean and std (floored at 1e-8: a constant column standardises to 0)."""
    return values.mean(0), np.maximum(values.std(0), 1e-8)


def proxy_moments(trajectories: dict[str, list[np.ndarray]], body: slice) -> tuple[np.ndarray, np.ndarray]:
    """Per-dimension mean and std of the body states of all proxy trajectories."""
    return moments(proxy_states(trajectories, body))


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
        return AffineMap(
            *proxy_moments(problem.expert_proxy, problem.expert_structure.body),
            *proxy_moments(problem.agent_proxy, problem.agent_structure.body),
        )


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
            raise MethodError(
                f"{self.name}: {problem.task}'s expert body has no dimension named "
                f"{', '.join(missing[:3])}{' …' if len(missing) > 3 else ''}"
            )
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
        return AffineMap(
            *proxy_moments(problem.expert_proxy, problem.expert_structure.body),
            *proxy_moments(problem.agent_proxy, problem.agent_structure.body),
            mixing,
        )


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


def replay_map(problem: AlignmentProblem, agent_demo_for: Callable[[str, int, np.ndarray], np.ndarray]) -> StateMap:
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
    """The bearing (rad) that the arena's symmetry turns a trajectory by: of the torso from the
    goal in a full ``state`` (a legged body), of the goal from the base (an arm, named by its
    ``theta1``); None for a body with neither (the cheetah's track coordinate)."""
    names = list(structure.names)
    goal = state[structure.goal]
    if "theta1" in names:
        return math.atan2(goal[1], goal[0])
    if "torso_x" not in names or "torso_y" not in names:
        return None
    return math.atan2(state[names.index("torso_y")] - goal[1], state[names.index("torso_x")] - goal[0])


class ProxyReplay:
    """Hand BCO the agent's *own* proxy demos instead of a mapped expert: for expert inference
    demo i, pooled agent proxy demo i (cycling through them), turned about the goal by the
    arena's rotational symmetry from its start's bearing to the expert demo's, and stretched to
    the expert demo's length (a state map keeps the expert's time course).

    On the arms the turn is about the base, from the proxy demo's goal bearing to the expert
    demo's (its first goal on the letter). It learns nothing and reads no hidden data: it uses
    the expert demos only to tell where each starts or aims, and the agent env only for the
    symmetry (``env.rotate_states``); it needs the task id, so it runs in the named protocol.
    Where the inference tasks are rigid images of proxy tasks it solves them (the v0 legs, the
    arms' corners: docs/headroom.md); a task
    that tests correspondence must leave it far below its ceiling. It looks each expert state up
    in the demos it was built from (:func:`lookup_map`), so it maps those demos, not states in
    general: it is a reference, not a method to learn from."""

    name = "proxy-replay"

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        from xdio_bench.tasks import get_task

        task = get_task(require_names(problem, self.name))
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


class JointReading:
    """An N-link arm's joints read as a 2-link arm's by their names: the agent's shoulder is the
    expert's (``theta1``), its elbow the sum of the expert's distal joints (``theta2`` …), rates
    likewise, then each dimension moment-matched to the agent's proxy statistics. Learning-free;
    it reads the names and their documented meaning, so it runs in the named protocol (M-R2R)."""

    name = "joint-reading"

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        require_names(problem, self.name)
        e, a = problem.expert_structure, problem.agent_structure
        expert, agent = list(e.names[e.body]), list(a.names[a.body])
        if (
            agent != ["theta1", "theta2", "dtheta1", "dtheta2"]
            or not expert
            or not all(n.startswith(("theta", "dtheta")) for n in expert)
        ):
            raise MethodError(f"{self.name}: {problem.task} is not an arm of joint angles seen by a 2-link arm")
        n = len(expert) // 2

        def read(body_states: np.ndarray) -> np.ndarray:
            q = np.asarray(body_states, dtype=np.float64)
            return np.stack([q[:, 0], q[:, 1:n].sum(1), q[:, n], q[:, n + 1 :].sum(1)], axis=1)

        matched = AffineMap(
            *moments(read(proxy_states(problem.expert_proxy, e.body))), *proxy_moments(problem.agent_proxy, a.body)
        )
        return lambda body_states: matched(read(body_states))


class KeypointGeometry:
    """A camera's image keypoints read as a planar 2-link arm, by their names and documented
    meaning (``u_elbow`` …: the elbow's and fingertip's image coordinates, the camera aimed at
    the arm's base, docs/camera_viewpoint.md); no pairs, no training.

    1. Foreshortening: the elbow moves on a circle about the base, which the camera shows, to
       first order, as an ellipse centred on the image origin. The centred ellipse fitted to the
       expert's proxy elbow points (least squares, closed form) is whitened back to a circle, and
       every keypoint and image velocity goes through that same linear map.
    2. The joint angles are then the image angles: θ1 of the elbow about the origin, θ2 of the
       forearm relative to it; their rates follow from the whitened velocities.
    3. Orientation: a mirrored view turns the elbow the other way; the sign whose elbow side
       matches the agent's own proxy demos is kept. Each dimension is then moment-matched to the
       agent's proxy statistics (the rotation between the image's and the arena's axes is a
       constant offset of θ1).

    Exact up to perspective where the camera looks straight down; it runs in the named protocol."""

    name = "keypoint-geometry"
    whiten = True
    KEYPOINTS = ("u_elbow", "v_elbow", "u_tip", "v_tip", "du_elbow", "dv_elbow", "du_tip", "dv_tip")

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        require_names(problem, self.name)
        e, a = problem.expert_structure, problem.agent_structure
        names = list(e.names[e.body])
        if not all(k in names for k in self.KEYPOINTS) or list(a.names[a.body])[:2] != ["theta1", "theta2"]:
            raise MethodError(f"{self.name}: {problem.task}'s expert is not a camera's keypoints of a 2-link arm")
        columns = np.array([names.index(k) for k in self.KEYPOINTS])
        expert_states = proxy_states(problem.expert_proxy, e.body)
        whiten = _circle_whitening(expert_states[:, columns[:2]]) if self.whiten else np.eye(2)
        agent_states = proxy_states(problem.agent_proxy, a.body)

        def angles(body_states: np.ndarray, mirror: float) -> np.ndarray:
            k = np.asarray(body_states, dtype=np.float64)[:, columns].reshape(-1, 4, 2) @ whiten.T
            k[:, :, 1] *= mirror
            elbow, tip, d_elbow, d_tip = k[:, 0], k[:, 1], k[:, 2], k[:, 3]
            fore, d_fore = tip - elbow, d_tip - d_elbow
            theta1 = np.arctan2(elbow[:, 1], elbow[:, 0])
            theta2 = np.angle(np.exp(1j * (np.arctan2(fore[:, 1], fore[:, 0]) - theta1)))
            rate1 = _angular_rate(elbow, d_elbow)
            return np.stack([theta1, theta2, rate1, _angular_rate(fore, d_fore) - rate1], axis=1)

        agent_side = np.mean(agent_states[:, 1] > 0) >= 0.5
        expert_side = np.mean(angles(expert_states, 1.0)[:, 1] > 0) >= 0.5
        mirror = 1.0 if expert_side == agent_side else -1.0
        # θ1 is cut where the arm never goes (the widest gap of its proxy angles): a reach that
        # crosses ±π in the image then stays continuous, and a linear moment match aligns it
        expert_cut = _widest_gap_cut(angles(expert_states, mirror)[:, 0])

        def read(body_states: np.ndarray) -> np.ndarray:
            q = angles(body_states, mirror)
            q[:, 0] = _cut_at(q[:, 0], expert_cut)
            return q

        agent_states[:, 0] = _cut_at(agent_states[:, 0], _widest_gap_cut(agent_states[:, 0]))
        matched = AffineMap(*moments(read(expert_states)), *moments(agent_states))
        return lambda body_states: matched(read(body_states))


class KeypointAngles(KeypointGeometry):
    """:class:`KeypointGeometry` without step 1: the image angles as they are. On the letter
    (VC-R2W) it traces more of it than the whitened map, on the corners less (docs/headroom.md)."""

    name = "keypoint-angles"
    whiten = False


def _circle_whitening(points: np.ndarray) -> np.ndarray:
    """The 2x2 linear map that turns the centred ellipse x^T M x = 1 best fitting ``points``
    (least squares in M's three entries) into the unit circle: M^(1/2)."""
    x, y = points[:, 0], points[:, 1]
    design = np.stack([x * x, 2 * x * y, y * y], axis=1)
    (p, q, r), *_ = np.linalg.lstsq(design, np.ones(len(points)), rcond=None)
    values, vectors = np.linalg.eigh(np.array([[p, q], [q, r]]))
    if np.any(values <= 0):
        raise MethodError("keypoint-geometry: the elbow's image points fit no ellipse about the image origin")
    return vectors @ np.diag(np.sqrt(values)) @ vectors.T


def _angular_rate(vector: np.ndarray, velocity: np.ndarray) -> np.ndarray:
    """d/dt of the angle of ``vector``: (x ẏ − y ẋ) / |x|²."""
    return (vector[:, 0] * velocity[:, 1] - vector[:, 1] * velocity[:, 0]) / np.maximum((vector**2).sum(1), 1e-12)


def _widest_gap_cut(angles: np.ndarray) -> float:
    """The middle of the widest arc of the circle that ``angles`` (rad) never visit."""
    a = np.sort(np.mod(angles, 2 * np.pi))
    gaps = np.diff(np.concatenate([a, [a[0] + 2 * np.pi]]))
    i = int(np.argmax(gaps))
    return float(a[i] + gaps[i] / 2)


def _cut_at(angles: np.ndarray, cut: float) -> np.ndarray:
    """``angles`` moved by multiples of 2π into [cut − 2π, cut)."""
    return np.mod(angles - cut, 2 * np.pi) + cut - 2 * np.pi
