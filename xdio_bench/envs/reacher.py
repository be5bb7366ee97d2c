"""The planar arms of xDIO: Reacher2, Reacher3, Reacher2Friction, Reacher2ThirdPerson."""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import Any, Literal

import mujoco
import numpy as np
from gymnasium import spaces

from xdio_bench.envs.base import StateStructure, XDIOMujocoEnv, closed_fraction

DEFAULT_CAMERA_CONFIG = {"trackbodyid": 0, "distance": 1.2, "elevation": -90.0, "azimuth": 90.0}


def set_joint_damping(root: Any, damping: float) -> None:
    """The ``model_edit`` of Reacher2Friction: every joint's default damping set to ``damping``."""
    root.default.joint.damping = float(damping)


class ReacherEnv(XDIOMujocoEnv):
    """
    ## Description
    A planar arm of ``n`` hinge-jointed links (2 or 3) whose fingertip must reach a fixed goal
    (``reward_type="reach"``) or visit a sequence of goals in order (``reward_type="trace"``: the
    writer task). All four arm domains of xDIO are instances of this class:

    | domain | ``xml_file`` | other arguments |
    |---|---|---|
    | Reacher2 | ``reacher2.xml`` | |
    | Reacher3 | ``reacher3.xml`` | |
    | Reacher2Friction | ``reacher2.xml`` | ``joint_damping=2.0`` |
    | Reacher2ThirdPerson | ``reacher2.xml`` | ``base_angle_offset=pi`` |

    ## Action Space
    ``Box(-1, 1, (n,), float32)``: the torque of each joint motor (gear 50). Actions outside the
    box are clipped before they are applied, and the control cost is computed on the applied
    action.

    ## Observation Space
    ``Box(-inf, inf, (2n + 2,), float64)``: joint angles θ1..θn in raw radians (θ1 plus
    ``base_angle_offset``: the third-person viewpoint), joint velocities θ̇1..θ̇n, then the current
    goal (x_g, y_g) in the world frame. ``state_structure`` names the body and goal slices.

    ## Rewards
    ``reach``: ``reward_dist + reward_ctrl`` with ``reward_dist = -‖fingertip - goal‖`` and
    ``reward_ctrl = -ctrl_cost_weight · ‖a‖²``.
    ``trace``: ``reward_vertex`` (``vertex_reward`` on a step that reaches the current goal)
    ``+ reward_step`` (``step_reward`` on every other step).
    Every term is in ``info``; they sum to the reward.

    ## Starting State
    Every joint angle ~ U(-0.1, 0.1), every joint velocity ~ U(-0.005, 0.005), drawn from
    ``env.np_random``. The first goal is active.

    ## Episode End
    Terminates when the fingertip is within ``goal_radius`` of the goal (``reach``) or of the
    last goal (``trace``). Truncates after ``max_episode_steps`` steps.

    ## Arguments
    See ``__init__``. Cross-domain tasks set these through ``gymnasium.make("xDIO/<task>-v0",
    domain=..., task=...)``; any argument may still be overridden as a keyword.

    ## Version History
    * v0: initial release (docs/specification.md §2–§3).
    """

    metadata = {"render_modes": ["human", "rgb_array", "depth_array", "rgbd_tuple"], "render_fps": 50}

    def __init__(
        self,
        xml_file: str = "reacher2.xml",
        goals: Sequence[Sequence[float]] = ((0.25, 0.0),),
        reward_type: Literal["reach", "trace"] = "reach",
        goal_radius: float = 0.02,
        ctrl_cost_weight: float = 0.1,
        vertex_reward: float = 100.0,
        step_reward: float = -1.0,
        joint_damping: float | None = None,
        base_angle_offset: float = 0.0,
        reset_qpos_noise: float = 0.1,
        reset_qvel_noise: float = 0.005,
        frame_skip: int = 2,
        max_episode_steps: int = 100,
        default_camera_config: dict[str, float] = DEFAULT_CAMERA_CONFIG,
        **kwargs: Any,
    ) -> None:
        if reward_type not in ("reach", "trace"):
            raise ValueError(f"reward_type must be 'reach' or 'trace', got {reward_type!r}")
        self.goals = np.asarray(goals, dtype=np.float64).reshape(-1, 2)
        if reward_type == "reach" and len(self.goals) != 1:
            raise ValueError("reward_type='reach' takes exactly one goal")
        self.reward_type = reward_type
        self.goal_radius = float(goal_radius)
        self.ctrl_cost_weight = float(ctrl_cost_weight)
        self.vertex_reward = float(vertex_reward)
        self.step_reward = float(step_reward)
        self.joint_damping = joint_damping
        self.base_angle_offset = float(base_angle_offset)
        self.reset_qpos_noise = float(reset_qpos_noise)
        self.reset_qvel_noise = float(reset_qvel_noise)
        self._goal_index = 0

        # A module-level function bound with functools.partial, not a closure: the env pickles.
        edit = functools.partial(set_joint_damping, damping=float(joint_damping)) if joint_damping is not None else None
        super().__init__(
            xml_file,
            frame_skip,
            max_episode_steps,
            model_edit=edit,
            default_camera_config=default_camera_config,
            **kwargs,
        )
        self.n_links = self.model.nq
        names = tuple(f"theta{i + 1}" for i in range(self.n_links))
        names += tuple(f"dtheta{i + 1}" for i in range(self.n_links))
        # A planar arm under gravity normal to its plane: nothing depends on θ1 itself.
        self.state_structure = StateStructure(names + ("x_goal", "y_goal"), invariant=(0,))
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.state_structure.dim,), np.float64)
        self._fingertip_id = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, "fingertip")
        self._obs = np.zeros(self.state_structure.dim)

    # -- what the body measures ------------------------------------------------------------
    @property
    def goal(self) -> np.ndarray:
        return self.goals[self._goal_index]

    @property
    def fingertip(self) -> np.ndarray:
        return self.data.site_xpos[self._fingertip_id, :2].copy()

    @property
    def link_lengths(self) -> np.ndarray:
        """Lengths of the links, read off the compiled model (body offsets and the fingertip)."""
        # body1.. are offset along their parent's x axis by the parent's link length.
        lengths = [float(self.model.body_pos[b, 0]) for b in range(2, 1 + self.n_links)]
        lengths.append(float(self.model.site_pos[self._fingertip_id, 0]))
        return np.asarray(lengths)

    def joint_states(self, body_states: np.ndarray) -> np.ndarray:
        """The arm's joint angles and velocities (n, 2n) behind rows of body states: the
        observation's ground-truth inverse (here: undo ``base_angle_offset``)."""
        q = np.array(np.atleast_2d(body_states), dtype=np.float64)
        q[:, 0] -= self.base_angle_offset
        return q

    def observe_joints(self, joint_states: np.ndarray) -> np.ndarray:
        """The body states (n, body_dim) that rows of joint angles and velocities are seen as."""
        s = np.array(np.atleast_2d(joint_states), dtype=np.float64)
        s[:, 0] += self.base_angle_offset
        return s

    def task_space_position(self, body_states: np.ndarray) -> np.ndarray:
        """Fingertip (x, y) of each row of ``body_states`` (n, body_dim), by forward kinematics.

        Ground truth for map diagnostics: two arms are in correspondence where their fingertips
        coincide, whatever their joint angles.
        """
        angles = np.cumsum(self.joint_states(body_states)[:, : self.n_links], axis=1)
        lengths = self.link_lengths
        return np.stack([(lengths * np.cos(angles)).sum(1), (lengths * np.sin(angles)).sum(1)], axis=1)

    # -- states recorded elsewhere (datasets, mapped demonstrations) -------------------------
    def set_body_state(self, body_state: np.ndarray, goal: np.ndarray | None = None) -> None:
        """Put the arm in ``body_state`` (the observation's body dims) without stepping physics.

        The inverse of :meth:`_get_obs` (:meth:`joint_states`: θ1 is reported plus
        ``base_angle_offset``; a camera's keypoints are unprojected) gives ``qpos`` and ``qvel``
        (the dm_control ``Physics`` way: state in, forward kinematics, ready to render). ``goal``
        (x, y), when given, selects the active goal of this task (the nearest of ``self.goals``)
        and moves the target marker there.
        """
        joints = self.joint_states(np.asarray(body_state, dtype=np.float64)[None])[0]
        n = self.n_links
        if goal is not None:
            self._goal_index = int(np.argmin(np.linalg.norm(self.goals - np.asarray(goal)[None], axis=1)))
            self._show_goal()
        self.set_state(joints[:n], joints[n : 2 * n])

    def rewards_from_states(self, states: np.ndarray, actions: np.ndarray) -> tuple[np.ndarray, bool, bool]:
        """Per-step rewards, ``terminated`` and ``truncated`` of a recorded episode, recomputed from
        its states ``(T + 1, dim)`` and applied actions ``(T, n)``.

        The datasets keep states and actions only; an export that needs rewards (Minari) gets
        what :meth:`step` returned, up to the precision of the stored states (float32).
        """
        states = np.asarray(states, dtype=np.float64)
        actions = np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0)
        s = self.state_structure
        goals = states[:-1, s.goal]
        distance = np.linalg.norm(self.task_space_position(states[1:, s.body]) - goals, axis=1)
        # An episode shorter than the limit can only have ended by reaching its (last) goal.
        terminated = bool(len(actions) < self.max_episode_steps or distance[-1] < self.goal_radius)
        if self.reward_type == "reach":
            rewards = -distance - self.ctrl_cost_weight * np.square(actions).sum(axis=1)
        else:
            # The goal dims move on to the next vertex on the step that reaches one.
            reached = np.any(states[1:, s.goal] != states[:-1, s.goal], axis=1)
            reached[-1] |= terminated
            rewards = np.where(reached, self.vertex_reward, self.step_reward)
        return rewards, terminated, (not terminated) and len(actions) >= self.max_episode_steps

    def rotate_states(self, states: np.ndarray, angle: float) -> np.ndarray:
        """Rows of full states turned by ``angle`` (rad) about the arm's base: the arena's
        symmetry (θ1 is invariant, so a turned trajectory is one the arm can perform)."""
        out = np.array(np.atleast_2d(states), dtype=np.float64)
        out[:, 0] += angle
        g = self.state_structure.goal
        c, s = np.cos(angle), np.sin(angle)
        out[:, g] = out[:, g] @ np.array([[c, s], [-s, c]])
        return out

    def episode_progress(self, states: np.ndarray) -> float:
        """The graded measure of a recorded episode (states ``(T + 1, dim)``), in [0, 1]: for a
        reach, the fraction of the start's fingertip distance to the goal closed by the last
        state (1 inside ``goal_radius``); for a trace, the fraction of the letter's vertices
        reached. It shows partial imitation that a success rate rounds to 0."""
        states = np.asarray(states, dtype=np.float64)
        s = self.state_structure
        tips = self.task_space_position(states[[0, -1]][:, s.body])
        if self.reward_type == "trace":
            # The goal dims move on to the next vertex on the step that reaches one.
            moved = int(np.any(states[1:, s.goal] != states[:-1, s.goal], axis=1).sum())
            last = np.linalg.norm(tips[1] - states[-1, s.goal]) < self.goal_radius
            return min(moved + int(last and moved == len(self.goals) - 1), len(self.goals)) / len(self.goals)
        goal = states[0, s.goal]
        start, end = (float(np.linalg.norm(tip - goal)) for tip in tips)
        return closed_fraction(start, end, self.goal_radius)

    def _get_obs(self) -> np.ndarray:
        n = self.n_links
        obs = self._obs
        obs[:n] = self.data.qpos
        obs[0] += self.base_angle_offset
        obs[n : 2 * n] = self.data.qvel
        obs[2 * n :] = self.goals[self._goal_index]
        return obs.copy()

    def _show_goal(self) -> None:
        self.data.mocap_pos[0, :2] = self.goals[self._goal_index]

    # -- the task --------------------------------------------------------------------------
    def step(self, action: np.ndarray):
        applied = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        self.do_simulation(applied, self.frame_skip)
        distance = float(np.linalg.norm(self.fingertip - self.goals[self._goal_index]))
        info: dict[str, Any] = {"distance": distance, "goal_index": self._goal_index}

        if self.reward_type == "reach":
            info["reward_dist"] = -distance
            info["reward_ctrl"] = -self.ctrl_cost_weight * float(np.square(applied).sum())
            terminated = distance < self.goal_radius
            reward = info["reward_dist"] + info["reward_ctrl"]
        else:
            reached = distance < self.goal_radius
            info["reward_vertex"] = self.vertex_reward if reached else 0.0
            info["reward_step"] = 0.0 if reached else self.step_reward
            terminated = reached and self._goal_index == len(self.goals) - 1
            if reached and not terminated:
                self._goal_index += 1
                self._show_goal()
            reward = info["reward_vertex"] + info["reward_step"]

        info["is_success"] = bool(terminated)
        truncated = self._tick() and not terminated
        if self.render_mode == "human":
            self.render()
        return self._get_obs(), reward, terminated, truncated, info

    def reset_model(self) -> np.ndarray:
        self._goal_index = 0
        qpos = self.np_random.uniform(-self.reset_qpos_noise, self.reset_qpos_noise, self.model.nq)
        qvel = self.np_random.uniform(-self.reset_qvel_noise, self.reset_qvel_noise, self.model.nv)
        self._show_goal()
        self.set_state(qpos, qvel)
        return self._get_obs()

    def _get_reset_info(self) -> dict[str, Any]:
        return {"distance": float(np.linalg.norm(self.fingertip - self.goal)), "goal_index": 0}
