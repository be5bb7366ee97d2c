"""The camera viewpoint (Reacher2Camera, VC-R2R, VC-R2W): what the camera sees, that the state
determines the arm, and that no affine map of it recovers the arm (docs/camera_viewpoint.md)."""

from __future__ import annotations

import gymnasium
import mujoco
import numpy as np
import pytest

import xdio_bench  # noqa: F401
from xdio_bench.data.store import load_trajectories
from xdio_bench.envs.reacher_camera import PinholeCamera
from xdio_bench.evaluation.ceilings import GroundTruthMap
from xdio_bench.evaluation.problem import build_problem
from xdio_bench.tasks import get_domain, get_task


def _world_to_pixel(camera: PinholeCamera, point: np.ndarray) -> np.ndarray:
    """An independent pinhole projection: camera frame from look-at vectors, then x/z, y/z."""
    forward = np.asarray(camera.target) - camera.position
    forward = forward / np.linalg.norm(forward)
    right = np.cross(forward, [0, 0, 1]) / np.linalg.norm(np.cross(forward, [0, 0, 1]))
    up = np.cross(right, forward)
    r = np.radians(camera.roll_deg)
    right, up = np.cos(r) * right + np.sin(r) * up, np.cos(r) * up - np.sin(r) * right
    rel = point - camera.position
    return camera.focal * np.array([rel @ right, rel @ up]) / (rel @ forward)


def test_state_is_mujocos_elbow_and_fingertip_through_the_camera():
    env = get_domain("Reacher2Camera").make("corner-SW")
    obs, _ = env.reset(seed=1)
    rng = np.random.default_rng(0)
    dt = env.dt
    for _ in range(30):
        prev = obs
        obs, *_ = env.step(rng.uniform(-1, 1, 2))
        mujoco.mj_kinematics(env.model, env.data)  # mj_step leaves xpos one substep behind qpos
        elbow, tip = env.data.xpos[env.model.body("body1").id], env.data.site_xpos[env._fingertip_id]
        np.testing.assert_allclose(obs[0:2], _world_to_pixel(env.camera, elbow), atol=1e-9)
        np.testing.assert_allclose(obs[2:4], _world_to_pixel(env.camera, tip), atol=1e-9)
        # The velocities are the time derivatives of the image coordinates (finite difference,
        # to first order over one 0.02 s step).
        np.testing.assert_allclose((obs[0:4] - prev[0:4]) / dt, (obs[4:8] + prev[4:8]) / 2, atol=0.02)
    np.testing.assert_allclose(obs[8:], env.goal)


def test_the_state_determines_the_joint_state_exactly():
    env = get_domain("Reacher2Camera").make()
    rng = np.random.default_rng(0)
    joints = np.column_stack(
        [rng.uniform(-np.pi + 1e-3, np.pi, 500), rng.uniform(-3, 3, 500), rng.normal(0, 5, 500), rng.normal(0, 5, 500)]
    )
    np.testing.assert_allclose(env.joint_states(env.observe_joints(joints)), joints, atol=1e-9)


def test_no_affine_map_of_the_camera_state_recovers_the_arm():
    """Even fitted on hidden, paired states, the best affine map misses the fingertip by
    centimetres (measured 3.2 cm on these corner demos), more than the reach tasks' 2 cm goal radius:
    the projection and the angles behind it are not linear."""
    camera_env, arm = get_domain("Reacher2Camera").make(), get_domain("Reacher2").make()
    states = np.concatenate(
        [
            np.concatenate(load_trajectories("Reacher2Camera", t).states[:50])
            for t in ("corner-NE", "corner-NW", "corner-SW", "corner-SE")
        ]
    )
    joints = camera_env.joint_states(states[:, :8])
    design = np.column_stack([states[:, :8], np.ones(len(states))])
    weights, *_ = np.linalg.lstsq(design, joints, rcond=None)
    miss = np.linalg.norm(arm.task_space_position(design @ weights) - arm.task_space_position(joints), axis=1)
    assert miss.mean() > 0.02


@pytest.mark.parametrize("task", ["VC-R2R", "VC-R2W", "V-R2R", "D-R2R"])
def test_ground_truth_map_puts_the_fingertip_where_the_experts_is(task):
    problem, hidden = build_problem(task, seed=0, num_demos=5)
    state_map = GroundTruthMap().fit(problem, seed=0)
    expert, agent = get_task(task).domain("expert").make(), get_task(task).domain("agent").make()
    for demos in problem.expert_inference.values():
        states = np.concatenate(demos)[:, : expert.state_structure.body_dim]
        mapped = state_map(states)
        np.testing.assert_allclose(agent.task_space_position(mapped), expert.task_space_position(states), atol=1e-5)


@pytest.mark.parametrize("env_id", ["xDIO/VC-R2R-v0", "xDIO/VC-R2W-v0"])
def test_camera_tasks_pair_the_camera_expert_with_the_first_person_arm(env_id):
    expert = gymnasium.make(env_id, domain="expert", task="proxy-0").unwrapped
    agent = gymnasium.make(env_id).unwrapped
    assert type(expert).__name__ == "ReacherCameraEnv" and expert.state_structure.body_dim == 8
    assert type(agent).__name__ == "ReacherEnv" and agent.state_structure.body_dim == 4


def test_a_camera_state_sets_the_arm_it_shows():
    """set_body_state (the render's replay) inverts the camera: the arm then shows that state."""
    env = get_domain("Reacher2Camera").make("corner-NW")
    env.reset(seed=0)
    for state in np.concatenate(load_trajectories("Reacher2Camera", "corner-NW").states[:3])[::7]:
        env.set_body_state(state[:8], goal=state[8:])
        np.testing.assert_allclose(env._get_obs(), state, atol=1e-5)  # float32 data


def test_the_ground_truth_ceiling_is_never_ranked():
    """A privileged method (it reads both domains' physics) is an oracle to the board."""
    from xdio_bench.leaderboard.validate import method_is_oracle

    assert method_is_oracle("ground-truth", "ground-truth", "x") is True
    assert method_is_oracle("moment-matching", "moment-matching", "x") is False
