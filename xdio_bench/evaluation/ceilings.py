"""The ceilings: for each task, the best state map known, built with what no method may see.

``ground-truth`` (:class:`GroundTruthMap`) reads both domains' physics (the arms) or the hidden
inference datasets (the legs). It is privileged: its entry is shown apart and never ranked, and
it is what the board's headroom rule measures a task against (docs/headroom.md). It lives in the
evaluation layer, beside the hidden data it reads, not among the learning-free references.
"""

from __future__ import annotations

import numpy as np

from xdio_bench.data.store import load_trajectories
from xdio_bench.methods import AlignmentProblem, MethodError, StateMap
from xdio_bench.references import replay_map
from xdio_bench.regression import fit_regression
from xdio_bench.seeding import SALT_GROUND_TRUTH_FIT, stream
from xdio_bench.tasks import CrossDomainTask, get_task

# The agent arms' base angle stays in about [-2.9, 2.5] rad on every arm task (the shipped
# Reacher2 data); a recovered angle is wrapped into the 2π window centred on that range's gap.
_BASE_ANGLE_WINDOW_TOP = 2.95


class GroundTruthMap:
    """The ceiling of a task: the best state map known, computed from both domains' physics
    (the arms) or fitted on hidden data (the legs).

    * The same arm seen or driven differently (V-R2R, V-R2W, VC-R2R, VC-R2W, D-R2R): the exact
      kinematic map, from the expert domain's observation back to the joint state behind it
      (``joint_states``), then forward to how the agent domain observes it (``observe_joints``).
    * Two arms of one reach (M-R2R: 3 links -> 2): the fingertip-preserving map. The expert's
      fingertip, by forward kinematics, is reached by the 2-link agent by inverse kinematics
      (:func:`two_link_inverse_kinematics`), on the elbow side the agent's own proxy demos use;
      velocities follow the fingertip's velocity through the agent's Jacobian (damped near the
      straight arm, where it is singular: every episode starts there).
    * Two legged bodies (M-A2A, M-A2C): no exact map exists (a gait is not a function of the
      other body's state). On v0 the ceiling is the best per-state regression we know: an MLP
      fitted on *hidden* time-aligned pairs of every inference task
      (:func:`time_aligned_regression`). It blurs the gaits (0.03 on M-A2A), so from v1 on the
      ceiling looks each expert demo's states up in a hidden agent demo of the same task, of the
      same rank by length, stretched to the expert demo's length (:func:`time_aligned_lookup`):
      it hands BCO the agent's own demos in the expert's time course.

    Which of these a task gets is its row's ``ceiling`` (``xdio_bench.tasks.TASKS``).

    Privileged: it reads both domains' physics or hidden data, which no method may; its entry is
    shown apart from the ranked ones, as the best a state map can do under the protocol."""

    name = "ground-truth"
    privileged = True

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        task = get_task(problem.task)
        if task.ceiling == "aligned-lookup":
            return time_aligned_lookup(task, problem)
        if task.ceiling == "aligned-regression":
            return time_aligned_regression(task, problem, seed)
        expert, agent = task.domain("expert").make(), task.domain("agent").make()
        if not all(hasattr(env, "joint_states") for env in (expert, agent)):
            raise MethodError(f"{self.name}: {problem.task}'s domains are not arms (no exact map)")
        same_arm = expert.n_links == agent.n_links and np.allclose(expert.link_lengths, agent.link_lengths)
        if not same_arm and agent.n_links != 2:
            raise MethodError(
                f"{self.name}: {problem.task}'s agent arm has {agent.n_links} links; "
                "the inverse-kinematics map is for 2-link agents"
            )

        if same_arm:

            def to_agent_joints(body_states: np.ndarray) -> np.ndarray:
                return expert.joint_states(body_states)
        else:
            # The elbow side: the sign of theta2 in most of the agent's own proxy states.
            theta2 = np.concatenate([t[:, 1] for ts in problem.agent_proxy.values() for t in ts])
            elbow = 1.0 if np.mean(theta2 > 0) >= 0.5 else -1.0

            def to_agent_joints(body_states: np.ndarray) -> np.ndarray:
                joints = expert.joint_states(body_states)
                n = expert.n_links
                tip, tip_velocity = arm_fingertip_motion(joints[:, :n], joints[:, n:], expert.link_lengths)
                return two_link_inverse_kinematics(tip, tip_velocity, agent.link_lengths, elbow)

        def ground_truth(body_states: np.ndarray) -> np.ndarray:
            joints = to_agent_joints(body_states)
            top = _BASE_ANGLE_WINDOW_TOP
            joints[:, 0] = top - (top - joints[:, 0]) % (2 * np.pi)
            return agent.observe_joints(joints)

        return ground_truth


def arm_fingertip_motion(
    angles: np.ndarray, velocities: np.ndarray, lengths: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Fingertip position and velocity (n, 2) each of a planar arm at joint ``angles`` (n, k)
    moving with joint ``velocities`` (n, k): forward kinematics and its Jacobian."""
    absolute = np.cumsum(angles, axis=1)  # each link's angle in the world
    absolute_rate = np.cumsum(velocities, axis=1)
    cos, sin = np.cos(absolute) * lengths, np.sin(absolute) * lengths
    tip = np.stack([cos.sum(1), sin.sum(1)], axis=1)
    tip_velocity = np.stack([-(sin * absolute_rate).sum(1), (cos * absolute_rate).sum(1)], axis=1)
    return tip, tip_velocity


# Reach kept inside (1 - margin) of the arm's full length, and the damping of the inverse
# Jacobian: a straight arm (every start) has a singular Jacobian, where the exact inverse would
# turn a small fingertip velocity into an unbounded joint velocity. The damping fades out as the
# elbow bends (|sin theta2| >= _IK_BENT): there the inverse is exact.
_IK_REACH_MARGIN = 1e-3
_IK_DAMPING = 1e-2
_IK_BENT = 0.2


def two_link_inverse_kinematics(
    tip: np.ndarray, tip_velocity: np.ndarray, lengths: np.ndarray, elbow: float
) -> np.ndarray:
    """Joint angles and velocities (n, 4) of a 2-link arm whose fingertip is at ``tip`` (n, 2)
    moving with ``tip_velocity`` (n, 2); ``elbow`` (+1 or -1) is the sign of theta2. Points out
    of reach are pulled onto the reachable annulus."""
    l1, l2 = float(lengths[0]), float(lengths[1])
    radius = np.linalg.norm(tip, axis=1)
    radius = np.clip(radius, abs(l1 - l2) + _IK_REACH_MARGIN, (l1 + l2) * (1 - _IK_REACH_MARGIN))
    cos2 = np.clip((radius**2 - l1**2 - l2**2) / (2 * l1 * l2), -1.0, 1.0)
    theta2 = elbow * np.arccos(cos2)
    theta1 = np.arctan2(tip[:, 1], tip[:, 0]) - np.arctan2(l2 * np.sin(theta2), l1 + l2 * np.cos(theta2))
    a1, a12 = theta1, theta1 + theta2
    jacobian = np.empty((len(tip), 2, 2))
    jacobian[:, 0, 0] = -l1 * np.sin(a1) - l2 * np.sin(a12)
    jacobian[:, 0, 1] = -l2 * np.sin(a12)
    jacobian[:, 1, 0] = l1 * np.cos(a1) + l2 * np.cos(a12)
    jacobian[:, 1, 1] = l2 * np.cos(a12)
    # Damped least squares, J^T (J J^T + λ² I)^-1 v, with λ² fading to 0 on a bent arm.
    damping = _IK_DAMPING**2 * np.clip(1.0 - (np.sin(theta2) / _IK_BENT) ** 2, 0.0, 1.0)
    gram = jacobian @ jacobian.transpose(0, 2, 1) + damping[:, None, None] * np.eye(2)
    rates = np.einsum("nji,nj->ni", jacobian, np.linalg.solve(gram, tip_velocity[:, :, None])[:, :, 0])
    return np.stack([theta1, theta2, rates[:, 0], rates[:, 1]], axis=1)


# The regression of the legged ceiling: the locomotion BCO's network size and budget.
_ALIGNED_HIDDEN = (256, 256)
_ALIGNED_STEPS = 20_000


def time_aligned_pairs(expert: np.ndarray, agent: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pair every state of ``agent`` (T_A + 1, d_A) with ``expert`` (T_E + 1, d_E) interpolated at
    the same fraction of its episode: the correspondence "same progress through the demo"."""
    at = np.linspace(0.0, len(expert) - 1, len(agent))
    grid = np.arange(len(expert))
    matched = np.stack([np.interp(at, grid, expert[:, j]) for j in range(expert.shape[1])], axis=1)
    return matched, agent


def time_aligned_regression(task: CrossDomainTask, problem: AlignmentProblem, seed: int) -> StateMap:
    """The legs' ceiling map: body state of the expert -> body state of the agent, an MLP fitted
    on demo i of each domain's *hidden* inference datasets paired at the same normalised time
    (privileged: no method sees the agent's inference data or a pairing)."""
    e_body, a_body = problem.expert_structure.body, problem.agent_structure.body
    xs, ys = [], []
    for split in task.inference_splits:
        domain_task = task.domain_task(split)
        expert = load_trajectories(task.expert, domain_task).states
        agent = load_trajectories(task.agent, domain_task).states
        for e, a in zip(expert, agent):
            x, y = time_aligned_pairs(np.asarray(e[:, e_body], np.float64), np.asarray(a[:, a_body], np.float64))
            xs.append(x)
            ys.append(y)
    x, y = np.concatenate(xs), np.concatenate(ys)
    mean, std = y.mean(0), np.maximum(y.std(0), 1e-6)
    rng = stream(seed, SALT_GROUND_TRUTH_FIT)
    model = fit_regression(x, (y - mean) / std, _ALIGNED_HIDDEN, _ALIGNED_STEPS, 1e-3, 256, rng)
    return lambda body_states: model.numpy_forward(body_states) * std + mean


def time_aligned_lookup(task: CrossDomainTask, problem: AlignmentProblem) -> StateMap:
    """The v1 legs' ceiling map: each state of an expert inference demo -> the state of a
    *hidden* agent demo of the same task at the same fraction of its episode. Demos are paired
    by rank of length (the expert's k-th shortest with the agent's demo at the same quantile), so
    every pair stretches by about the same factor: pairing demo i with demo i mixes tempos
    (docs/headroom.md measures what that costs). Privileged: no method sees the agent's inference
    data."""
    pairs: dict[str, list[np.ndarray]] = {}
    for split, demos in problem.expert_inference.items():
        hidden = load_trajectories(task.agent, task.domain_task(split)).states
        by_length = sorted(range(len(hidden)), key=lambda j: (len(hidden[j]), j))
        rank = np.argsort(np.argsort([len(d) for d in demos], kind="stable"), kind="stable")
        quantiles = rank / max(len(demos) - 1, 1)
        pairs[split] = [hidden[by_length[int(round(q * (len(hidden) - 1)))]] for q in quantiles]
    return replay_map(problem, lambda split, i, demo: pairs[split][i])
