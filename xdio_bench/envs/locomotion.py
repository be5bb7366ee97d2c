"""The legged bodies of xDIO: Ant4, Ant6 and HalfCheetah, all reaching the centre of a circle.

Every locomotion task (docs/specification.md §3) starts the body on a 2° arc of a circle of radius 5 m centred at
the task's angle, facing the centre; the goal is the centre. A task may also set a waypoint
(``via``) that the body must pass within ``via_tolerance`` of before the goal counts: the route
tasks of the v1 legged benchmarks (docs/headroom.md). :class:`LocomotionEnv` holds what the
three bodies share (goal, success, reward, its orderings); :class:`AntEnv` and
:class:`HalfCheetahEnv` say what each body measures and how it is placed.

Per step the reward is ``reward_progress + reward_step + reward_ctrl + reward_success +
reward_fall``: progress toward the goal per second (the distance clamped at the success radius;
with a waypoint, the length of the route still to go: to the waypoint, then on to the goal),
-1, a control cost, +100 on success, and on a fall the forfeited steps at the worst per-step
cost. That design makes a faster success beat a slower one and any success beat any fall; the
derivation is docs/specification.md §3, the tests are in ``tests/test_locomotion.py``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
from gymnasium import spaces

from xdio_bench.envs.base import StateStructure, XDIOMujocoEnv, closed_fraction

# The distance from the torso to a leg's hip in the gymnasium ant: |(0.2, 0.2)|.
_ANT_HIP_OFFSET = 0.2 * math.sqrt(2.0)


class LocomotionEnv(XDIOMujocoEnv):
    """What Ant4, Ant6 and HalfCheetah share: the goal at the circle's centre, the start on an
    arc, success, the time limit and the reward (module docstring). Subclasses implement
    :meth:`torso_xy`, :meth:`_fallen`, :meth:`_get_obs` and :meth:`_place`."""

    metadata = {"render_modes": ["human", "rgb_array", "depth_array", "rgbd_tuple"], "render_fps": 20}

    def __init__(
        self,
        xml_file: str,
        goal: Sequence[float] = (0.0, 0.0),
        arc_center_deg: float = 0.0,
        arc_width_deg: float = 2.0,
        start_radius: float = 5.0,
        start_yaw_offset: float = 0.0,
        via: Sequence[float] | None = None,
        via_tolerance: float = 1.0,
        goal_radius: float = 0.5,
        success_reward: float = 100.0,
        step_reward: float = -1.0,
        ctrl_cost_weight: float = 1.0 / 400.0,
        reset_qpos_noise: float = 0.1,
        reset_qvel_noise: float = 0.1,
        frame_skip: int = 5,
        max_episode_steps: int = 400,
        model_edit=None,
        **kwargs: Any,
    ) -> None:
        self.goal = np.asarray(goal, dtype=np.float64).reshape(2)
        self.arc_center_deg = float(arc_center_deg)
        self.arc_width_deg = float(arc_width_deg)
        self.start_radius = float(start_radius)
        self.start_yaw_offset = float(start_yaw_offset)  # 0: facing the goal; pi: facing away
        # The waypoint, (distance from the goal in m, bearing in degrees from the arc's centre):
        # (2.5, 60) lies 2.5 m from the goal, 60 degrees round from the start's direction.
        self.via_polar = None if via is None else (float(via[0]), float(via[1]))
        self.via_tolerance = float(via_tolerance)
        self.via = None if self.via_polar is None else self._via_point(*self.via_polar)
        self._leg = 0 if self.via is not None else 1  # 0: on the way to the waypoint; 1: on to the goal
        self.goal_radius = float(goal_radius)
        self.success_reward = float(success_reward)
        self.step_reward = float(step_reward)
        self.ctrl_cost_weight = float(ctrl_cost_weight)
        self.reset_qpos_noise = float(reset_qpos_noise)
        self.reset_qvel_noise = float(reset_qvel_noise)
        self.start_angle = math.radians(self.arc_center_deg)  # the sampled angle of this episode
        self._clamped_distance = self.start_radius
        self._reset_options: dict[str, Any] = {}
        super().__init__(xml_file, frame_skip, max_episode_steps, model_edit=model_edit, **kwargs)
        self.model.body("goal_marker").pos[:2] = self.goal  # cosmetic: the mocap marker

    # -- what every body measures -----------------------------------------------------------
    def torso_xy(self) -> np.ndarray:
        """The torso's horizontal position in the world frame shared by the domains of a task."""
        raise NotImplementedError

    def goal_distance(self) -> float:
        """The torso's horizontal distance to the goal."""
        return float(np.linalg.norm(self.torso_xy() - self.goal))

    def distance(self) -> float:
        """What the reward and success measure: the distance to the goal, or with a waypoint the
        route still to go (to the waypoint and on to the goal until it is passed)."""
        if self._leg == 1:
            return self.goal_distance()
        return self._via_distance() + self._via_to_goal

    @property
    def target(self) -> np.ndarray:
        """Where the body is heading now, in the coordinates of :meth:`_via_point`: the
        waypoint until it is passed, then the goal. The experts steer by it."""
        return self.via if self._leg == 0 else self._goal_point()

    def _via_point(self, radius: float, bearing_deg: float) -> np.ndarray:
        """The waypoint in the body's route coordinates (an ant: world x, y)."""
        angle = math.radians(self.arc_center_deg + bearing_deg)
        return self.goal + radius * np.array([math.cos(angle), math.sin(angle)])

    def _goal_point(self) -> np.ndarray:
        return self.goal

    def _via_distance(self) -> float:
        return float(np.linalg.norm(self.torso_xy() - self.via))

    def _route_positions(self, states: np.ndarray) -> np.ndarray:
        """Each full state's position in route coordinates (an ant: torso x, y)."""
        raise NotImplementedError

    @property
    def _via_to_goal(self) -> float:
        return float(np.linalg.norm(self.via - self._goal_point()))

    def _update_leg(self) -> None:
        if self._leg == 0 and self._via_distance() < self.via_tolerance:
            self._leg = 1

    def _fallen(self) -> bool:
        return False

    # -- states recorded elsewhere (datasets, mapped demonstrations) -------------------------
    def set_body_state(self, body_state: np.ndarray, goal: np.ndarray | None = None) -> None:
        """Put the body in ``body_state`` (the observation's body dims: ``qpos`` then ``qvel``,
        every coordinate the body has) without stepping physics. ``goal`` is accepted for the
        arms' signature; a locomotion task's goal is fixed."""
        del goal
        body_state = np.asarray(body_state, dtype=np.float64)
        nq, nv = self.model.nq, self.model.nv
        self.set_state(self._valid_qpos(body_state[:nq].copy()), body_state[nq : nq + nv].copy())

    def _valid_qpos(self, qpos: np.ndarray) -> np.ndarray:
        return qpos

    def _goal_distances(self, states: np.ndarray) -> np.ndarray:
        """The torso's distance to the goal in each row of ``states`` (full states)."""
        raise NotImplementedError

    def _distances(self, states: np.ndarray) -> np.ndarray:
        """:meth:`distance` at each row of a recorded episode ``states`` (T + 1, dim), the
        waypoint counted as passed from the first state after the reset within its tolerance
        (as :meth:`step` decides it)."""
        goal = self._goal_distances(states)
        if self.via is None:
            return goal
        to_via = np.linalg.norm(self._route_positions(states) - self.via[None], axis=1)
        near = np.flatnonzero(to_via[1:] < self.via_tolerance)
        passed = len(states) if len(near) == 0 else int(near[0]) + 1
        return np.concatenate([to_via[:passed] + self._via_to_goal, goal[passed:]])

    def _fallen_states(self, states: np.ndarray) -> np.ndarray:
        return np.zeros(len(states), dtype=bool)

    def episode_progress(self, states: np.ndarray) -> float:
        """The graded measure of a recorded episode (states ``(T + 1, dim)``), in [0, 1]: the
        fraction of the start's distance to the goal radius closed by the last state (a fall
        counts where the torso came down; with a waypoint, of the route's length). A walk that
        stalls 1 m short scores about 0.15 but closes 0.78 of the way: partial imitation the
        score hides."""
        distance = self._distances(np.asarray(states, dtype=np.float64))[[0, -1]]  # every state: the waypoint
        return closed_fraction(float(distance[0]), float(distance[1]), self.goal_radius)

    def rewards_from_states(self, states: np.ndarray, actions: np.ndarray) -> tuple[np.ndarray, bool, bool]:
        """Per-step rewards, ``terminated`` and ``truncated`` of a recorded episode, recomputed from
        its states ``(T + 1, dim)`` and applied actions ``(T, n)`` with the terms of :meth:`step`.

        The datasets keep states and actions only; an export that needs rewards (Minari) gets
        what :meth:`step` returned, up to the precision of the stored states (float32).
        """
        states = np.asarray(states, dtype=np.float64)
        actions = np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0)
        t = np.arange(1, len(actions) + 1)
        distance = self._distances(states)
        clamped = np.maximum(distance, self.goal_radius)
        fallen = self._fallen_states(states[1:])
        success = (distance[1:] < self.goal_radius) & ~fallen
        rewards = (
            (clamped[:-1] - clamped[1:]) / self.dt
            + self.step_reward
            - self.ctrl_cost_weight * np.square(actions).sum(axis=1) / actions.shape[1]
            + np.where(success, self.success_reward, 0.0)
            + np.where(fallen, -(self.max_episode_steps - t) * (1.0 + self.ctrl_cost_weight), 0.0)
        )
        terminated = bool(success[-1] or fallen[-1])
        return rewards, terminated, (not terminated) and len(actions) >= self.max_episode_steps

    def _place(self, angle: float, radius: float, yaw_offset: float) -> None:
        """Put the body at ``radius`` from the goal in direction ``angle``, facing the goal
        (plus ``yaw_offset``), with the reset noise drawn from ``self.np_random``."""
        raise NotImplementedError

    # -- the task ----------------------------------------------------------------------------
    def step(self, action: np.ndarray):
        applied = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        self.do_simulation(applied, self.frame_skip)
        if self.via is not None:
            self._update_leg()
        distance = self.distance()
        clamped = max(distance, self.goal_radius)
        fallen = self._fallen()
        success = distance < self.goal_radius and not fallen
        truncated = self._tick()

        info: dict[str, Any] = {
            "reward_progress": (self._clamped_distance - clamped) / self.dt,
            "reward_step": self.step_reward,
            "reward_ctrl": -self.ctrl_cost_weight * float(applied @ applied) / applied.size,
            "reward_success": self.success_reward if success else 0.0,
            "reward_fall": (
                -(self.max_episode_steps - self._elapsed_steps) * (1.0 + self.ctrl_cost_weight) if fallen else 0.0
            ),
        }
        reward = sum(info.values())
        self._clamped_distance = clamped
        terminated = success or fallen
        info.update(distance=distance, is_success=success, fallen=fallen, torso_xy=self.torso_xy())
        if self.via is not None:
            info["via_passed"] = self._leg == 1
        if self.render_mode == "human":
            self.render()
        return self._get_obs(), reward, terminated, truncated and not terminated, info

    def reset_model(self) -> np.ndarray:
        opts = self._reset_options
        half = math.radians(self.arc_width_deg) / 2.0
        angle = opts.get("angle")
        if angle is None:
            angle = math.radians(self.arc_center_deg) + self.np_random.uniform(-half, half)
        radius = float(opts.get("radius", self.start_radius))
        self.start_angle = float(angle)
        self._leg = 0 if self.via is not None else 1
        self._place(float(angle), radius, float(opts.get("yaw_offset", self.start_yaw_offset)))
        self._clamped_distance = max(self.distance(), self.goal_radius)
        return self._get_obs()

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """``options`` may override the start for training or diagnostics: ``angle`` (radians,
        instead of a draw from the task's arc), ``radius`` (m) and ``yaw_offset`` (radians away
        from facing the goal). The benchmark never passes them."""
        self._reset_options = dict(options or {})
        return super().reset(seed=seed, options=options)

    def _get_reset_info(self) -> dict[str, Any]:
        return {"distance": self.distance(), "torso_xy": self.torso_xy(), "start_angle": self.start_angle}


def torso_up_z(qpos: np.ndarray) -> float:
    """The world z of an ant torso's up-vector from its free joint's quaternion (w, x, y, z)."""
    _, x, y, _ = qpos[3:7]
    return float(1.0 - 2.0 * (x * x + y * y))


def add_legs(root: Any) -> None:
    """The ``model_edit`` of Ant6: two more legs on the gymnasium ant, along +x and -x.

    Each copies a diagonal leg turned onto the axis: the same segment lengths and radii, hip
    range ±30°, ankle range 30°..70° about the horizontal axis z × (leg direction) (the four
    original legs are the same up to the sign convention of their axes), gear 150.
    """
    torso = root.find("body", "torso")
    for k, sign in ((5, 1.0), (6, -1.0)):
        o = sign * _ANT_HIP_OFFSET
        leg = torso.add("body", name=f"leg_{k}", pos=[0, 0, 0])
        leg.add("geom", name=f"aux_{k}_geom", type="capsule", size=[0.08], fromto=[0, 0, 0, o, 0, 0])
        aux = leg.add("body", name=f"aux_{k}", pos=[o, 0, 0])
        aux.add("joint", name=f"hip_{k}", type="hinge", axis=[0, 0, 1], pos=[0, 0, 0], range=[-30, 30])
        aux.add("geom", name=f"leg_{k}_geom", type="capsule", size=[0.08], fromto=[0, 0, 0, o, 0, 0])
        foot = aux.add("body", name=f"foot_{k}", pos=[o, 0, 0])
        foot.add("joint", name=f"ankle_{k}", type="hinge", axis=[0, sign, 0], pos=[0, 0, 0], range=[30, 70])
        foot.add("geom", name=f"ankle_{k}_geom", type="capsule", size=[0.08], fromto=[0, 0, 0, 2 * o, 0, 0])
    for k in (5, 6):
        for part in ("hip", "ankle"):
            root.actuator.add("motor", joint=f"{part}_{k}", gear=[150], ctrllimited="true", ctrlrange=[-1, 1])


class AntEnv(LocomotionEnv):
    """
    ## Description
    The gymnasium ant (a torso sphere with 4 two-segment legs; ``n_legs=6`` adds two legs along
    ±x, the Ant6 domain) must walk from the circle of radius ``start_radius`` (5 m) to its centre,
    the goal. Domains:

    | domain | ``xml_file`` | other arguments |
    |---|---|---|
    | Ant4 | ``ant4.xml`` | |
    | Ant6 | ``ant4.xml`` | ``n_legs=6`` (legs added with ``dm_control.mjcf``: :func:`add_legs`) |

    ## Action Space
    ``Box(-1, 1, (2 n_legs,), float32)``: hip and ankle torques (gear 150), in the actuator order
    of gymnasium's ant (hip_4, ankle_4, hip_1, ankle_1, hip_2, ankle_2, hip_3, ankle_3) then
    hip_5, ankle_5, hip_6, ankle_6 for Ant6. Actions are clipped before they are applied.

    ## Observation Space
    ``Box(-inf, inf, (15 + 4 n_legs,), float64)`` (31 for Ant4, 39 for Ant6), docs/specification.md §2: torso x, y,
    z (world frame, m); torso orientation quaternion (w, x, y, z); the joint angles (hip_1,
    ankle_1, ..., raw radians); torso linear velocity (world frame, m/s) and angular velocity
    (torso frame, rad/s) — MuJoCo's free-joint velocities; the joint velocities; the goal
    (x_g, y_g) in the world frame. ``state_structure`` names every dimension.

    ## Rewards
    ``reward_progress + reward_step + reward_ctrl + reward_success + reward_fall``: progress toward
    the goal per second, -1 per step, -``ctrl_cost_weight`` · mean(a²), +100 on success, and on a
    fall the forfeited steps at the worst per-step cost. The module docstring derives the two
    orderings the design guarantees. Every term is in ``info``; they sum to the reward.

    ## Starting State
    The torso at ``start_radius`` from the goal at an angle drawn uniformly from the task's arc
    (``arc_center_deg`` ± ``arc_width_deg``/2), at height 0.75 m, yawed so that its +x axis points
    at the goal; joint angles ``U(-0.1, 0.1)`` around the rest pose, every velocity
    ``0.1 · N(0, 1)``, drawn from ``env.np_random``.

    ## Episode End
    Terminates with success when the torso is within ``goal_radius`` (0.5 m) of the goal
    (``info["is_success"]``); terminates as a failure when the ant falls: torso z outside
    ``healthy_z_range`` ([0.2, 1.0]) or its up-vector's z < 0 (``info["fallen"]``; a fall
    within the goal radius is a fall). Truncates after ``max_episode_steps`` (400) steps.

    ## Arguments
    See ``__init__`` and :class:`LocomotionEnv`. Cross-domain tasks set them through
    ``gymnasium.make("xDIO/<task>-v0", domain=..., task=...)``; any argument may be overridden.

    ## Version History
    * v0: initial release (docs/specification.md §2–§3). timestep 0.01 s, frame skip 5 (dt 0.05 s).
    * The ``via`` / ``via_tolerance`` arguments (a waypoint before the goal) came with the v1
      legged tasks (M-A2A-v1's detours, M-A2C-v1's overshoots); without them every number is
      what it was.
    """

    def __init__(
        self,
        xml_file: str = "ant4.xml",
        n_legs: Literal[4, 6] = 4,
        healthy_z_range: tuple[float, float] = (0.2, 1.0),
        default_camera_config: dict[str, float] | None = None,
        **kwargs: Any,
    ) -> None:
        if n_legs not in (4, 6):
            raise ValueError(f"n_legs must be 4 or 6, got {n_legs!r}")
        self.n_legs = int(n_legs)
        self.healthy_z_range = (float(healthy_z_range[0]), float(healthy_z_range[1]))
        super().__init__(
            xml_file,
            model_edit=add_legs if n_legs == 6 else None,
            default_camera_config=default_camera_config or {"trackbodyid": 1, "distance": 6.0},
            **kwargs,
        )
        joints = [self.model.joint(j).name for j in range(1, self.model.njnt)]
        names = ("torso_x", "torso_y", "torso_z", "quat_w", "quat_x", "quat_y", "quat_z")
        names += tuple(joints)
        names += ("vel_x", "vel_y", "vel_z", "angvel_x", "angvel_y", "angvel_z")
        names += tuple(f"d{j}" for j in joints)
        # Flat ground: the dynamics do not depend on where the torso stands.
        self.state_structure = StateStructure(names + ("x_goal", "y_goal"), invariant=(0, 1))
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.state_structure.dim,), np.float64)

    def torso_xy(self) -> np.ndarray:
        return self.data.qpos[:2].copy()

    def task_space_position(self, body_states: np.ndarray) -> np.ndarray:
        """Torso (x, y) of each row of ``body_states``: ground truth for map diagnostics (two ants
        are in correspondence where their torsos stand on the same spot)."""
        return np.atleast_2d(body_states)[:, :2].copy()

    def up_z(self) -> float:
        """The world z of the torso's up-vector (1 upright, < 0 upside down)."""
        return torso_up_z(self.data.qpos)

    def _fallen(self) -> bool:
        z = float(self.data.qpos[2])
        low, high = self.healthy_z_range
        return not (low <= z <= high) or self.up_z() < 0.0

    def _valid_qpos(self, qpos: np.ndarray) -> np.ndarray:
        # A mapped state's quaternion need not be unit length: normalise it (identity if zero).
        norm = float(np.linalg.norm(qpos[3:7]))
        qpos[3:7] = qpos[3:7] / norm if norm > 1e-9 else (1.0, 0.0, 0.0, 0.0)
        return qpos

    def _goal_distances(self, states: np.ndarray) -> np.ndarray:
        return np.linalg.norm(states[:, :2] - self.goal[None], axis=1)

    def _route_positions(self, states: np.ndarray) -> np.ndarray:
        return states[:, :2]

    def _fallen_states(self, states: np.ndarray) -> np.ndarray:
        low, high = self.healthy_z_range
        z = states[:, 2]
        up = 1.0 - 2.0 * (states[:, 4] ** 2 + states[:, 5] ** 2)
        return (z < low) | (z > high) | (up < 0.0)

    def rotate_states(self, states: np.ndarray, angle: float) -> np.ndarray:
        """Rows of full states turned by ``angle`` (rad) about the goal, the arena's symmetry:
        torso position, heading and world-frame linear velocity turn; the joints and the
        body-frame angular velocity do not."""
        out = np.array(np.atleast_2d(states), dtype=np.float64)
        c, s = np.cos(angle), np.sin(angle)
        turn = np.array([[c, s], [-s, c]])
        nq = self.model.nq
        out[:, :2] = (out[:, :2] - self.goal) @ turn + self.goal
        out[:, nq : nq + 2] = out[:, nq : nq + 2] @ turn
        w, x, y, z = out[:, 3].copy(), out[:, 4].copy(), out[:, 5].copy(), out[:, 6].copy()
        hw, hz = np.cos(angle / 2.0), np.sin(angle / 2.0)  # yaw quaternion (hw, 0, 0, hz) times q
        out[:, 3], out[:, 4] = hw * w - hz * z, hw * x - hz * y
        out[:, 5], out[:, 6] = hw * y + hz * x, hw * z + hz * w
        return out

    def _get_obs(self) -> np.ndarray:
        return np.concatenate([self.data.qpos, self.data.qvel, self.goal])

    def _place(self, angle: float, radius: float, yaw_offset: float) -> None:
        qpos = self.init_qpos.copy()
        qpos[:2] = self.goal + radius * np.array([math.cos(angle), math.sin(angle)])
        yaw = angle + math.pi + yaw_offset
        qpos[3:7] = (math.cos(yaw / 2.0), 0.0, 0.0, math.sin(yaw / 2.0))
        n = self.model.nq - 7
        qpos[7:] += self.np_random.uniform(-self.reset_qpos_noise, self.reset_qpos_noise, n)
        qvel = self.reset_qvel_noise * self.np_random.standard_normal(self.model.nv)
        self.set_state(qpos, qvel)


class HalfCheetahEnv(LocomotionEnv):
    """
    ## Description
    Gymnasium's planar half-cheetah must run to the centre of the circle. It is planar, so its
    track is laid along the radius from its start to the centre: the rootx slider measures the
    signed distance along that track with the centre (the goal) at ``rootx = 0`` and the start at
    ``rootx = -start_radius``. The world position of its torso is
    ``goal - rootx · (cos φ, sin φ)`` with φ the start angle drawn from the task's arc
    (``info["torso_xy"]``). **Its own state cannot tell the arcs apart**: every task of this domain
    is the same run of 5 m forward; the goal dims (x_g, y_g) are the world-frame goal, as in the
    other domains of the task, and the arc only decides where in the world the track lies.

    ## Action Space
    ``Box(-1, 1, (6,), float32)``: torques of bthigh, bshin, bfoot, fthigh, fshin, ffoot (gears
    120, 90, 60, 120, 60, 30). Actions are clipped before they are applied.

    ## Observation Space
    ``Box(-inf, inf, (20,), float64)``, docs/specification.md §2: rootx (track position, m), rootz (m), rooty
    (pitch, rad), the 6 joint angles, the 9 velocities of those, then (x_g, y_g) in the world frame.

    ## Rewards
    As :class:`AntEnv` (progress per second along the track, -1 per step, control cost, +100 on
    success); the cheetah cannot fall (a cheetah on its back may still run), so
    ``reward_fall`` is always 0.

    ## Starting State
    ``rootx = -start_radius`` exactly; every other position ``U(-0.1, 0.1)`` around the rest pose
    and every velocity ``0.1 · N(0, 1)`` (gymnasium's HalfCheetah-v5 reset noise), drawn from
    ``env.np_random``; facing the goal (+x along the track).

    ## Episode End
    Terminates with success when ``|rootx| < goal_radius`` (0.5 m): the torso within 0.5 m of the
    goal. Truncates after ``max_episode_steps`` (400) steps.

    ## Arguments
    See ``__init__`` and :class:`LocomotionEnv`.

    ## Version History
    * v0: initial release (docs/specification.md §2–§3). timestep 0.01 s, frame skip 5 (dt 0.05 s).
    * The ``via`` / ``via_tolerance`` arguments (a waypoint before the goal) came with the v1
      legged tasks (M-A2A-v1's detours, M-A2C-v1's overshoots); without them every number is
      what it was.
    """

    def __init__(
        self,
        xml_file: str = "halfcheetah.xml",
        default_camera_config: dict[str, float] | None = None,
        **kwargs: Any,
    ) -> None:
        self._track_direction = np.array([1.0, 0.0])
        super().__init__(
            xml_file, default_camera_config=default_camera_config or {"trackbodyid": 1, "distance": 4.0}, **kwargs
        )
        joints = tuple(self.model.joint(j).name for j in range(self.model.njnt))
        names = joints + tuple(f"d{j}" for j in joints)
        # Flat track: the dynamics do not depend on rootx.
        self.state_structure = StateStructure(names + ("x_goal", "y_goal"), invariant=(0,))
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.state_structure.dim,), np.float64)

    def torso_xy(self) -> np.ndarray:
        return self.goal - float(self.data.qpos[0]) * self._track_direction

    def goal_distance(self) -> float:
        return abs(float(self.data.qpos[0]))

    def _goal_distances(self, states: np.ndarray) -> np.ndarray:
        return np.abs(states[:, 0])

    # The cheetah's route coordinate is rootx (the goal at 0): a waypoint must lie on its track,
    # on the near side of the goal (bearing 0) or past it (bearing 180).
    def _via_point(self, radius: float, bearing_deg: float) -> np.ndarray:
        if bearing_deg % 360.0 not in (0.0, 180.0):
            raise ValueError(
                f"HalfCheetah is planar: a waypoint must lie on its track (bearing 0 or 180 "
                f"degrees), got {bearing_deg!r}"
            )
        return np.array([radius if bearing_deg % 360.0 == 180.0 else -radius])

    def _goal_point(self) -> np.ndarray:
        return np.zeros(1)

    def _via_distance(self) -> float:
        return abs(float(self.data.qpos[0]) - float(self.via[0]))

    def _route_positions(self, states: np.ndarray) -> np.ndarray:
        return states[:, :1]

    def rotate_states(self, states: np.ndarray, angle: float) -> np.ndarray:
        """The arena's symmetry leaves the cheetah's state as it is: the state is measured
        along the track, wherever in the world the track lies (the class docstring)."""
        del angle
        return np.array(np.atleast_2d(states), dtype=np.float64)

    def _get_obs(self) -> np.ndarray:
        return np.concatenate([self.data.qpos, self.data.qvel, self.goal])

    def _place(self, angle: float, radius: float, yaw_offset: float) -> None:
        del yaw_offset  # planar: the cheetah always faces along its track
        self._track_direction = np.array([math.cos(angle), math.sin(angle)])
        qpos = self.init_qpos + self.np_random.uniform(-self.reset_qpos_noise, self.reset_qpos_noise, self.model.nq)
        qpos[0] = -radius
        qvel = self.reset_qvel_noise * self.np_random.standard_normal(self.model.nv)
        self.set_state(qpos, qvel)
