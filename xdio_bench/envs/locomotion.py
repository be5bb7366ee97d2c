"""The legged bodies of xDIO: Ant4, Ant6 and HalfCheetah, all reaching the centre of a circle.

Every locomotion task (docs/specification.md §3) starts the body on a 2° arc of a circle of radius 5 m centred at
the task's angle, facing the centre; the goal is the centre. A task may also set a waypoint
(``via``) that the body must pass within ``via_tolerance`` of before the goal counts: the route
tasks of the v1 legged benchmarks (docs/headroom.md). :class:`LocomotionEnv` holds what the
three bodies share (goal, route, success, fall, reward); :class:`~xdio_bench.envs.ant.AntEnv`
and :class:`~xdio_bench.envs.halfcheetah.HalfCheetahEnv` say what each body measures and how it
is placed: the abstract methods of :class:`LocomotionEnv`.

Per step the reward is ``reward_progress + reward_step + reward_ctrl + reward_success +
reward_fall``: progress toward the goal per second (the distance clamped at the success radius;
with a waypoint, the length of the route still to go: to the waypoint, then on to the goal),
-1, a control cost, +100 on success, and on a fall the forfeited steps at the worst per-step
cost. That design makes a faster success beat a slower one and any success beat any fall; the
derivation is docs/specification.md §3, the tests are in ``tests/test_locomotion.py``.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import Any

import numpy as np

from xdio_bench.envs.base import XDIOMujocoEnv, closed_fraction


class LocomotionEnv(XDIOMujocoEnv, ABC):
    """What Ant4, Ant6 and HalfCheetah share: the goal at the circle's centre, the start on an
    arc, the route through a waypoint, success, the time limit and the reward (module docstring).

    A body implements the abstract methods: what it observes (:meth:`_get_obs`), where its torso
    is (:meth:`torso_xy`; :meth:`_goal_distances` and :meth:`_route_positions` in recorded full
    states), how it is placed at a start (:meth:`_place`), and, if it can fall, when it has
    (:meth:`_fallen_states`). A body whose route is not the plane (the planar cheetah's track)
    also overrides the route geometry (:meth:`_via_point`, :meth:`_goal_point`,
    :meth:`_via_distance`).

    The fall rule and the reward terms are written once, on recorded states, and a step applies
    them to its own state. The distance to go is computed twice, live (:meth:`distance`) and
    over a recorded episode (:meth:`_distances`), because the two differ in the last bit (a
    vector norm against a row norm) and every shipped number was made with its own: a step's
    rewards with the live one, an episode's progress with the recorded one
    (``tests/test_locomotion.py`` checks they agree)."""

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

    # -- what a body implements ---------------------------------------------------------------
    @abstractmethod
    def torso_xy(self) -> np.ndarray:
        """The torso's horizontal position in the world frame shared by the domains of a task."""

    @abstractmethod
    def _get_obs(self) -> np.ndarray:
        """The observation: the full state (``state_structure``)."""

    @abstractmethod
    def _goal_distances(self, states: np.ndarray) -> np.ndarray:
        """The torso's distance to the goal in each row of ``states`` (full states)."""

    @abstractmethod
    def _route_positions(self, states: np.ndarray) -> np.ndarray:
        """Each full state's position in route coordinates (an ant: torso x, y)."""

    @abstractmethod
    def _place(self, angle: float, radius: float, yaw_offset: float) -> None:
        """Put the body at ``radius`` from the goal in direction ``angle``, facing the goal
        (plus ``yaw_offset``), with the reset noise drawn from ``self.np_random``."""

    def _fallen_states(self, states: np.ndarray) -> np.ndarray:
        """Whether the body has fallen, in each row of ``states`` (full states): never, unless
        the body says otherwise."""
        return np.zeros(len(states), dtype=bool)

    # -- what every body measures -----------------------------------------------------------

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

    @property
    def _via_to_goal(self) -> float:
        return float(np.linalg.norm(self.via - self._goal_point()))

    def _update_leg(self) -> None:
        if self._leg == 0 and self._via_distance() < self.via_tolerance:
            self._leg = 1

    def _fallen(self) -> bool:
        return bool(self._fallen_states(self._get_obs()[None])[0])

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
        distance = self._distances(states)
        clamped = np.maximum(distance, self.goal_radius)
        fallen = self._fallen_states(states[1:])
        success = (distance[1:] < self.goal_radius) & ~fallen
        terms = self._reward_terms(
            clamped[:-1] - clamped[1:], np.square(actions).sum(axis=1), success, fallen, np.arange(1, len(actions) + 1)
        )
        rewards = sum(terms.values())
        terminated = bool(success[-1] or fallen[-1])
        return rewards, terminated, (not terminated) and len(actions) >= self.max_episode_steps

    def _reward_terms(self, closed: Any, ctrl_sum: Any, success: Any, fallen: Any, elapsed: Any) -> dict[str, Any]:
        """The reward's terms (module docstring) of a step, or as arrays of every step of a
        recorded episode: ``closed`` the clamped distance to go it closed (m), ``ctrl_sum`` the
        applied action's sum of squares, ``elapsed`` the steps taken once it is done."""
        n = self.model.nu  # the action dimension
        return {
            "reward_progress": closed / self.dt,
            "reward_step": self.step_reward,
            "reward_ctrl": -self.ctrl_cost_weight * ctrl_sum / n,
            "reward_success": np.where(success, self.success_reward, 0.0),
            "reward_fall": np.where(fallen, -(self.max_episode_steps - elapsed) * (1.0 + self.ctrl_cost_weight), 0.0),
        }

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

        terms = self._reward_terms(
            self._clamped_distance - clamped, float(applied @ applied), success, fallen, self._elapsed_steps
        )
        info: dict[str, Any] = {name: float(value) for name, value in terms.items()}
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
