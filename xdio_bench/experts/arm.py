"""Analytic expert for the planar arms: inverse kinematics for the goal, PD control to it.

The expert reads the physics directly (joint angles without the third-person offset, joint
velocities, the current goal); docs/specification.md §4 lets an expert observe whatever helps it. The datasets
record the §2 state, not what the expert saw.

Inverse kinematics always takes the positive-elbow solution so that the demonstrations of one
goal are unimodal: BC would average two elbow solutions into a pose that reaches neither.
For the 3-link arm the redundancy is resolved by bending both distal joints equally, which has a
closed form: with links of length l and equal bends β the tip lies at distance l(1 + 2 cos β)
in direction θ1 + β. The morphology dial's 4- to 6-link arms bend every distal joint alike too
(:func:`equal_bends_inverse_kinematics`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from xdio_bench.envs.reacher import ReacherEnv


def inverse_kinematics(goal: np.ndarray, link_lengths: np.ndarray) -> np.ndarray:
    """Joint angles that put the fingertip of a planar 2- or 3-link arm on ``goal``."""
    x, y = float(goal[0]), float(goal[1])
    r = np.hypot(x, y)
    heading = np.arctan2(y, x)
    if len(link_lengths) == 2:
        l1, l2 = link_lengths
        r = np.clip(r, abs(l1 - l2) + 1e-6, l1 + l2 - 1e-6)
        elbow = np.arccos(np.clip((r**2 - l1**2 - l2**2) / (2 * l1 * l2), -1.0, 1.0))
        shoulder = heading - np.arctan2(l2 * np.sin(elbow), l1 + l2 * np.cos(elbow))
        return np.array([shoulder, elbow])
    if len(link_lengths) == 3 and np.allclose(link_lengths, link_lengths[0]):
        link = link_lengths[0]
        r = np.clip(r, 1e-6, 3 * link - 1e-6)
        bend = np.arccos(np.clip((r / link - 1.0) / 2.0, -1.0, 1.0))
        return np.array([heading - bend, bend, bend])
    if len(link_lengths) > 3 and np.allclose(link_lengths, link_lengths[0]):
        return equal_bends_inverse_kinematics(r, heading, len(link_lengths), float(link_lengths[0]))
    raise ValueError(f"no inverse kinematics for links {link_lengths}")


def equal_bends_inverse_kinematics(r: float, heading: float, n: int, length: float) -> np.ndarray:
    """Joint angles of an n-link arm of equal links whose n - 1 distal joints bend alike by β:
    the links' directions θ1 + kβ sum to a tip at distance l·sin(nβ/2)/sin(β/2), in direction
    θ1 + (n − 1)β/2 (the 3-link closed form above is the case n = 3). The distance falls from
    n·l at β = 0 to 0 at β = 2π/n, so one β in between puts the tip at ``r``."""
    from scipy.optimize import brentq

    r = float(np.clip(r, 1e-6, n * length - 1e-6))

    def reach(beta):
        return length * np.sin(n * beta / 2) / np.sin(beta / 2) - r

    bend = brentq(reach, 1e-9, 2 * np.pi / n - 1e-9, xtol=1e-12)
    return np.array([heading - (n - 1) * bend / 2, *[bend] * (n - 1)])


# The 4+-link arms' base-angle targets lie in (top − 2π, top]: their walls' and corners' targets
# span about −182° to +133°.
BASE_TARGET_WINDOW_TOP = np.radians(160.0)


@dataclass
class ArmExpert:
    """IK + PD controller for :class:`ReacherEnv` (every arm domain, reach and trace tasks).

    ``noise_std`` adds Gaussian action noise (before clipping) so that demonstrations differ.
    """

    kp: float = 4.0
    kd: float = 0.6
    noise_std: float = 0.0

    @property
    def expert_id(self) -> str:
        return f"arm-ik-pd-v0(kp={self.kp},kd={self.kd},noise_std={self.noise_std})"

    def act(self, env: ReacherEnv, rng: np.random.Generator | None = None) -> np.ndarray:
        target = inverse_kinematics(env.goal, env.link_lengths)
        error = target - env.data.qpos
        if env.n_links < 4:
            error[0] = (error[0] + np.pi) % (2 * np.pi) - np.pi  # the base joint is unlimited: the short way
        else:
            # Arms of 4+ links curl their base past -180 degrees for corner-SW (θ1 = heading −
            # (n − 1)β/2 ≈ −182° at n = 6), where the short way flips with the start's noise and
            # the demos split into two routes, which no imitation can average. The base target is
            # taken in one fixed window instead (it holds every wall and corner target of these arms).
            top = BASE_TARGET_WINDOW_TOP
            error[0] = top - (top - target[0]) % (2 * np.pi) - env.data.qpos[0]
        action = self.kp * error - self.kd * env.data.qvel
        if self.noise_std > 0:
            if rng is None:
                raise ValueError("a noisy expert needs an rng")
            action = action + rng.normal(0.0, self.noise_std, action.shape)
        return np.clip(action, -1.0, 1.0).astype(np.float32)
