"""Behaviour of the arm domains (docs/specification.md §2–§3)."""

from __future__ import annotations

import math

import gymnasium
import numpy as np
import pytest

import xdio_bench  # noqa: F401
from xdio_bench.experts import evaluate_expert, get_expert
from xdio_bench.tasks import CORNER_GOALS, DOMAINS, LETTER_C, WALL_GOALS, get_domain

ARMS = ["Reacher2", "Reacher3", "Reacher2Friction", "Reacher2ThirdPerson", "Reacher2Camera"]
# the morphology dial's arms (docs/dials.md); the camera levels' expert is Reacher2Camera's physics
DIAL_ARMS = ["Reacher2Twin", "Reacher4", "Reacher5", "Reacher6"]


@pytest.mark.parametrize(
    "domain,dims", [("Reacher2", 6), ("Reacher3", 8), ("Reacher2Friction", 6), ("Reacher2ThirdPerson", 6)]
)
def test_state_layout(domain, dims):
    env = get_domain(domain).make("corner-NW")
    s = env.state_structure
    assert s.dim == dims and s.body == slice(0, dims - 2) and s.goal == slice(dims - 2, dims)
    obs, _ = env.reset(seed=0)
    np.testing.assert_allclose(obs[s.goal], CORNER_GOALS["corner-NW"])
    n = env.n_links
    np.testing.assert_array_equal(obs[n : 2 * n], env.data.qvel)


def test_geometry_matches_spec():
    two, three = get_domain("Reacher2").make(), get_domain("Reacher3").make()
    for env in (two, three):
        env.reset(seed=0)
        env.set_state(np.zeros(env.model.nq), np.zeros(env.model.nv))
        np.testing.assert_allclose(env.fingertip, [0.3, 0.0], atol=1e-9)  # same 0.3 m reach
        np.testing.assert_allclose(env.model.actuator_gear[:, 0], 50.0)
        np.testing.assert_allclose(env.model.dof_damping, 1.0)
        np.testing.assert_allclose(env.model.dof_armature, 1.0)
        assert env.model.opt.timestep == 0.01 and env.frame_skip == 2
    np.testing.assert_allclose(get_domain("Reacher2Friction").make().model.dof_damping, 2.0)


@pytest.mark.parametrize("domain", ARMS)
def test_reset_distribution(domain):
    env = get_domain(domain).make()
    for seed in range(20):
        obs, _ = env.reset(seed=seed)
        n = env.n_links
        joints = env.joint_states(obs[env.state_structure.body])[0]  # the observation's inverse
        assert np.all(np.abs(joints[:n]) <= 0.1) and np.all(np.abs(joints[n:]) <= 0.005 + 1e-12)


def test_reaching_the_goal_terminates():
    env = get_domain("Reacher2").make("wall-N")
    env.reset(seed=0)
    from xdio_bench.experts.arm import inverse_kinematics

    env.set_state(inverse_kinematics(np.array(WALL_GOALS["wall-N"]), np.array([0.15, 0.15])), np.zeros(2))
    _, reward, terminated, truncated, info = env.step(np.zeros(2))
    assert terminated and not truncated and info["is_success"] and info["distance"] < 0.02
    assert reward == pytest.approx(-info["distance"])


def test_truncation_at_100_steps_and_clipped_control_cost():
    env = get_domain("Reacher2").make("corner-SW")
    env.reset(seed=0)
    for t in range(100):  # noqa: B007 (t is read after the loop)
        _, reward, terminated, truncated, info = env.step(np.array([5.0, -5.0]))  # clipped to ±1
        assert info["reward_ctrl"] == pytest.approx(-0.1 * 2.0)
        if terminated:
            pytest.fail("a saturated spin should not land on the SW corner")
    assert truncated and t == 99


def test_third_person_is_reacher2_with_theta1_shifted_by_pi():
    first, third = get_domain("Reacher2").make("corner-NE"), get_domain("Reacher2ThirdPerson").make("corner-NE")
    a, _ = first.reset(seed=3)
    b, _ = third.reset(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(100):
        shift = np.zeros_like(a)
        shift[0] = math.pi
        np.testing.assert_allclose(b, a + shift, rtol=0, atol=1e-12)
        action = rng.uniform(-1, 1, 2)
        a, ra, ta, *_ = first.step(action)
        b, rb, tb, *_ = third.step(action)
        assert ra == rb and ta == tb
        if ta:
            break


def test_friction_arm_is_slower_under_the_same_torques():
    nominal, friction = get_domain("Reacher2").make(), get_domain("Reacher2Friction").make()
    speeds = {}
    for name, env in (("nominal", nominal), ("friction", friction)):
        env.reset(seed=0)
        env.set_state(np.zeros(2), np.zeros(2))
        for _ in range(20):
            obs, *_ = env.step(np.array([0.5, 0.5]))
        speeds[name] = np.abs(obs[2:4])
    # Measured: 6.87 vs 8.23 rad/s after 0.4 s (damping 2 vs 1 against unit armature).
    assert np.all(speeds["friction"] < 0.9 * speeds["nominal"])


def test_writer_rewards_vertices_and_ends_after_the_last():
    env = gymnasium.make("xDIO/V-R2W-v0").unwrapped
    obs, _ = env.reset(seed=0)
    np.testing.assert_allclose(obs[-2:], LETTER_C[0])
    expert = get_expert("Reacher2", noise_std=0.0)
    vertex_steps, total, steps = [], 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(expert.act(env))
        steps += 1
        total += reward
        assert reward in (100.0, -1.0)
        if reward == 100.0:
            vertex_steps.append(steps)
            if not terminated:  # the next vertex is now the goal
                np.testing.assert_allclose(obs[-2:], LETTER_C[len(vertex_steps)])
        if terminated or truncated:
            break
    assert terminated and len(vertex_steps) == len(LETTER_C) and env.max_episode_steps == 300
    assert total == 100.0 * len(LETTER_C) - (steps - len(LETTER_C))


@pytest.mark.parametrize("bad", [{"domain": "oracle"}, {"task": "inference-7"}])
def test_unknown_domain_or_task_lists_the_valid_ones(bad):
    with pytest.raises(ValueError, match="valid: .*(agent|inference-0)"):
        gymnasium.make("xDIO/M-R2R-v0", **bad)


@pytest.mark.parametrize("domain", ARMS + DIAL_ARMS)
def test_arm_expert_meets_the_bar(domain):
    """docs/specification.md §4: ≥ 98 % success on every task over 100 seeded episodes, as demonstrator too."""
    for noise in (0.0, 0.1):
        table = evaluate_expert(domain, n_episodes=100, noise_std=noise)
        assert set(table) == set(DOMAINS[domain].tasks)
        for task, row in table.items():
            assert row["success_rate"] >= 0.98, (domain, task, noise, row)


def test_offscreen_rendering_shows_the_arm():
    """Headless rgb_array rendering (EGL from scripts/setup.sh; MUJOCO_GL defaults to egl)."""
    env = gymnasium.make("xDIO/V-R2W-v0", render_mode="rgb_array")
    env.reset(seed=0)
    image = env.render()
    env.close()
    assert image.shape == (480, 480, 3) and image.dtype == np.uint8
    assert image.std() > 10  # not a blank frame
