"""Reacher2Camera: the 2-link arm as a fixed camera sees it (the camera-viewpoint tasks VC-R2R,
VC-R2W). The physics, task and expert are Reacher2's; only the state differs: image-plane
keypoints instead of joint angles (docs/camera_viewpoint.md gives the camera and the formulas)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from xdio_bench.envs.base import StateStructure
from xdio_bench.envs.reacher import ReacherEnv

# The arm moves in the plane z = ARM_PLANE_HEIGHT (reacher2.xml: body0 at z 0.01).
ARM_PLANE_HEIGHT = 0.01


@dataclass(frozen=True)
class PinholeCamera:
    """A pinhole camera looking at ``target`` from ``distance`` m, at ``azimuth_deg`` about the
    world z axis and ``elevation_deg`` above the arm's plane, rolled by ``roll_deg`` about its
    optical axis; ``focal`` is the focal length in image-plane units (image coordinates are
    focal · x_c / z_c, focal · y_c / z_c in the camera frame, z_c the depth)."""

    azimuth_deg: float = 210.0
    elevation_deg: float = 40.0
    roll_deg: float = 25.0
    distance: float = 0.45
    focal: float = 1.0
    target: tuple[float, float, float] = (0.0, 0.0, ARM_PLANE_HEIGHT)

    @property
    def position(self) -> np.ndarray:
        az, el = np.radians(self.azimuth_deg), np.radians(self.elevation_deg)
        offset = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
        return np.asarray(self.target) + self.distance * offset

    @property
    def rotation(self) -> np.ndarray:
        """World -> camera rotation; rows are the camera's right, up and forward axes."""
        forward = np.asarray(self.target) - self.position
        forward /= np.linalg.norm(forward)
        right = np.cross(forward, [0.0, 0.0, 1.0])
        if np.linalg.norm(right) < 1e-9:
            # Straight down: right is the limit of the tilted camera's, which does not depend on
            # the elevation (the tilted formula is kept as it was: the shipped data used it).
            az = np.radians(self.azimuth_deg)
            right = np.array([-np.sin(az), np.cos(az), 0.0])
        right /= np.linalg.norm(right)
        up = np.cross(right, forward)
        roll = np.radians(self.roll_deg)
        right, up = (np.cos(roll) * right + np.sin(roll) * up, -np.sin(roll) * right + np.cos(roll) * up)
        return np.stack([right, up, forward])

    def project(self, points: np.ndarray, velocities: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Image coordinates (n, 2) of world points (n, 3) and their time derivatives (n, 2)."""
        p = (np.asarray(points, dtype=np.float64) - self.position) @ self.rotation.T
        dp = np.asarray(velocities, dtype=np.float64) @ self.rotation.T
        z = p[:, 2:3]
        uv = self.focal * p[:, :2] / z
        duv = self.focal * (dp[:, :2] * z - p[:, :2] * dp[:, 2:3]) / z**2
        return uv, duv

    def unproject(
        self, uv: np.ndarray, duv: np.ndarray, height: float = ARM_PLANE_HEIGHT
    ) -> tuple[np.ndarray, np.ndarray]:
        """The inverse of :meth:`project` for points on the plane z = ``height``: world (x, y)
        positions (n, 2) and velocities (n, 2) from image coordinates and their derivatives."""
        uv, duv = np.atleast_2d(uv).astype(np.float64), np.atleast_2d(duv).astype(np.float64)
        rays = np.concatenate([uv / self.focal, np.ones((len(uv), 1))], axis=1) @ self.rotation
        c = self.position
        depth = (height - c[2]) / rays[:, 2]
        xy = c[:2] + depth[:, None] * rays[:, :2]
        # The image velocity is J ẋ with J the 2x2 Jacobian of (x, y) -> (u, v) on the plane,
        # exact column by column: project's derivative along the unit x and y directions.
        points = np.concatenate([xy, np.full((len(xy), 1), height)], axis=1)
        jac = np.empty((len(xy), 2, 2))
        for k in range(2):
            direction = np.zeros((len(xy), 3))
            direction[:, k] = 1.0
            _, jac[:, :, k] = self.project(points, direction)
        return xy, np.linalg.solve(jac, duv[:, :, None])[:, :, 0]


class ReacherCameraEnv(ReacherEnv):
    """
    ## Description
    Reacher2 (:class:`ReacherEnv` with ``reacher2.xml``) observed through a fixed pinhole camera
    (:class:`PinholeCamera`): the third-person viewpoint as a camera in the world sees it. The
    physics, the reward, the start state and the episode end are Reacher2's; the expert acts on
    the underlying arm (its joints), as every arm expert does.

    ## Observation Space
    ``Box(-inf, inf, (10,), float64)``: the image-plane coordinates (u, v) of the elbow and of
    the fingertip, their time derivatives, then the current goal (x_g, y_g) in the world frame
    (the task's goal, shared by both domains of a task, not something the camera measures). The
    elbow and fingertip positions determine both joint angles and their derivatives the joint
    velocities, so the state is Markov.

    ## Arguments
    ``camera``: a :class:`PinholeCamera`, or a mapping of its fields (default: the one of VC-R2R
    and VC-R2W; the viewpoint dial's levels are ``xdio_bench.tasks.CAMERA_LEVELS``); every other
    argument is :class:`ReacherEnv`'s.

    ## Version History
    * v0: initial release (the camera-viewpoint tasks; the viewpoint dial's cameras).
    """

    def __init__(self, camera: PinholeCamera | Mapping[str, Any] | None = None, **kwargs: Any) -> None:
        if kwargs.get("base_angle_offset"):
            raise ValueError("ReacherCameraEnv sees the arm through its camera; base_angle_offset does not apply")
        self.camera = camera if isinstance(camera, PinholeCamera) else PinholeCamera(**(camera or {}))
        super().__init__(**kwargs)
        if self.n_links != 2:
            raise ValueError(f"ReacherCameraEnv is a 2-link arm; {kwargs.get('xml_file')} has {self.n_links}")
        names = ("u_elbow", "v_elbow", "u_tip", "v_tip", "du_elbow", "dv_elbow", "du_tip", "dv_tip", "x_goal", "y_goal")
        self.state_structure = StateStructure(names)
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.state_structure.dim,), np.float64)
        self._obs = np.zeros(self.state_structure.dim)

    def keypoints(self, joint_states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World positions (n, 2, 3) of elbow and fingertip and their velocities, from rows of
        (θ1, θ2, θ̇1, θ̇2), by forward kinematics."""
        q = np.atleast_2d(joint_states).astype(np.float64)
        l1, l2 = self.link_lengths
        a1, a2 = q[:, 0], q[:, 0] + q[:, 1]
        w1, w2 = q[:, 2], q[:, 2] + q[:, 3]
        n = len(q)
        pos, vel = np.zeros((n, 2, 3)), np.zeros((n, 2, 3))
        pos[:, :, 2] = ARM_PLANE_HEIGHT
        pos[:, 0, :2] = l1 * np.stack([np.cos(a1), np.sin(a1)], 1)
        pos[:, 1, :2] = pos[:, 0, :2] + l2 * np.stack([np.cos(a2), np.sin(a2)], 1)
        vel[:, 0, :2] = l1 * w1[:, None] * np.stack([-np.sin(a1), np.cos(a1)], 1)
        vel[:, 1, :2] = vel[:, 0, :2] + l2 * w2[:, None] * np.stack([-np.sin(a2), np.cos(a2)], 1)
        return pos, vel

    def observe_joints(self, joint_states: np.ndarray) -> np.ndarray:
        """Body states (n, 8) that rows of (θ1, θ2, θ̇1, θ̇2) are seen as."""
        pos, vel = self.keypoints(joint_states)
        n = len(pos)
        uv, duv = self.camera.project(pos.reshape(-1, 3), vel.reshape(-1, 3))
        return np.concatenate([uv.reshape(n, 4), duv.reshape(n, 4)], axis=1)

    def joint_states(self, body_states: np.ndarray) -> np.ndarray:
        """The ground truth inverse of :meth:`observe_joints`: (θ1, θ2, θ̇1, θ̇2) per row, with
        θ1 in (−π, π] and θ2 in (−π, π]."""
        s = np.atleast_2d(body_states).astype(np.float64)
        n = len(s)
        xy, dxy = self.camera.unproject(s[:, 0:4].reshape(-1, 2), s[:, 4:8].reshape(-1, 2))
        xy, dxy = xy.reshape(n, 2, 2), dxy.reshape(n, 2, 2)
        elbow, link2 = xy[:, 0], xy[:, 1] - xy[:, 0]
        d_elbow, d_link2 = dxy[:, 0], dxy[:, 1] - dxy[:, 0]
        a1 = np.arctan2(elbow[:, 1], elbow[:, 0])
        a2 = np.arctan2(link2[:, 1], link2[:, 0])
        w1 = (elbow[:, 0] * d_elbow[:, 1] - elbow[:, 1] * d_elbow[:, 0]) / (elbow**2).sum(1)
        w2 = (link2[:, 0] * d_link2[:, 1] - link2[:, 1] * d_link2[:, 0]) / (link2**2).sum(1)
        theta2 = (a2 - a1 + np.pi) % (2 * np.pi) - np.pi
        return np.stack([a1, theta2, w1, w2 - w1], axis=1)

    def task_space_position(self, body_states: np.ndarray) -> np.ndarray:
        """Fingertip (x, y) of each body state: the camera's fingertip keypoint, unprojected."""
        s = np.atleast_2d(body_states)
        xy, _ = self.camera.unproject(s[:, 2:4], s[:, 6:8])
        return xy

    def _get_obs(self) -> np.ndarray:
        joints = np.concatenate([self.data.qpos, self.data.qvel])
        obs = self._obs
        obs[:8] = self.observe_joints(joints)[0]
        obs[8:] = self.goals[self._goal_index]
        return obs.copy()
