"""The ants (Ant4, Ant6): gymnasium's ant walking to the centre of the circle (the rules:
:mod:`xdio_bench.envs.locomotion`)."""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from gymnasium import spaces

from xdio_bench.envs.base import StateStructure
from xdio_bench.envs.locomotion import LocomotionEnv

# The distance from the torso to a leg's hip in the gymnasium ant: |(0.2, 0.2)|.
_ANT_HIP_OFFSET = 0.2 * math.sqrt(2.0)


def torso_up_z(qpos: np.ndarray) -> Any:
    """The world z of an ant torso's up-vector from its free joint's quaternion (w, x, y, z):
    of one ``qpos`` (or full state), or of each row of an array of them."""
    x, y = qpos[..., 4], qpos[..., 5]
    return 1.0 - 2.0 * (x * x + y * y)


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
        names: tuple[str, ...] = ("torso_x", "torso_y", "torso_z", "quat_w", "quat_x", "quat_y", "quat_z")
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
        return float(torso_up_z(self.data.qpos))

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
        # "not inside the band": a NaN height is a fall
        low, high = self.healthy_z_range
        z = states[:, 2]
        return ~((low <= z) & (z <= high)) | (torso_up_z(states) < 0.0)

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
