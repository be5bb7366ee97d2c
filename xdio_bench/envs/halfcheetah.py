"""The planar half-cheetah on a track along the circle's radius (the rules:
:mod:`xdio_bench.envs.locomotion`)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces

from xdio_bench.envs.base import StateStructure
from xdio_bench.envs.locomotion import LocomotionEnv


class PlanarTrack:
    """A planar body's track in the world: a line along the circle's radius, the goal at track
    coordinate 0 and the start at ``-start_radius``; ``direction`` (unit) points from the goal
    to the start, so the world position of track coordinate ``x`` is ``goal - x · direction``.
    A waypoint on the track is a track coordinate too: before the goal (bearing 0) or past it
    (bearing 180)."""

    def __init__(self) -> None:
        self.direction = np.array([1.0, 0.0])

    def lay(self, angle: float) -> None:
        """Lay the track toward a start in direction ``angle`` (radians) from the goal."""
        self.direction = np.array([math.cos(angle), math.sin(angle)])

    def world(self, goal: np.ndarray, x: float) -> np.ndarray:
        return goal - float(x) * self.direction

    @staticmethod
    def waypoint(radius: float, bearing_deg: float) -> np.ndarray:
        if bearing_deg % 360.0 not in (0.0, 180.0):
            raise ValueError(
                f"HalfCheetah is planar: a waypoint must lie on its track (bearing 0 or 180 "
                f"degrees), got {bearing_deg!r}"
            )
        return np.array([radius if bearing_deg % 360.0 == 180.0 else -radius])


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
        self.track = PlanarTrack()
        super().__init__(
            xml_file, default_camera_config=default_camera_config or {"trackbodyid": 1, "distance": 4.0}, **kwargs
        )
        joints = tuple(self.model.joint(j).name for j in range(self.model.njnt))
        names = joints + tuple(f"d{j}" for j in joints)
        # Flat track: the dynamics do not depend on rootx.
        self.state_structure = StateStructure(names + ("x_goal", "y_goal"), invariant=(0,))
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.state_structure.dim,), np.float64)

    def torso_xy(self) -> np.ndarray:
        return self.track.world(self.goal, self.data.qpos[0])

    def goal_distance(self) -> float:
        return abs(float(self.data.qpos[0]))

    def _goal_distances(self, states: np.ndarray) -> np.ndarray:
        return np.abs(states[:, 0])

    # The cheetah's route coordinate is rootx, its track coordinate (the goal at 0).
    def _via_point(self, radius: float, bearing_deg: float) -> np.ndarray:
        return PlanarTrack.waypoint(radius, bearing_deg)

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
        self.track.lay(angle)
        qpos = self.init_qpos + self.np_random.uniform(-self.reset_qpos_noise, self.reset_qpos_noise, self.model.nq)
        qpos[0] = -radius
        qvel = self.reset_qvel_noise * self.np_random.standard_normal(self.model.nv)
        self.set_state(qpos, qvel)
