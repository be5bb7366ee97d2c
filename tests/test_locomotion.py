"""The locomotion family (Ant4, Ant6, HalfCheetah; M-A2A, M-A2C): docs/specification.md §2–§4.

Gymnasium's checker, same-seed determinism and reward-term sums over every id are in the battery
of tests/test_envs.py; step throughput beside Ant-v5 / HalfCheetah-v5 in benchmarks/test_throughput.py.
"""

from __future__ import annotations

import dataclasses
import json
import math
import shutil

import numpy as np
import pytest

import xdio_bench  # noqa: F401  (registers the ids)
from xdio_bench._io import read_json
from xdio_bench.envs.ant import AntEnv
from xdio_bench.envs.halfcheetah import HalfCheetahEnv
from xdio_bench.tasks import DOMAINS, TASKS

LOCO_DOMAINS = ("Ant4", "Ant6", "HalfCheetah")
ARC_ANGLES = {
    "arc-0": 0,
    "arc-90": 90,
    "arc-180": 180,
    "arc-270": 270,
    "arc-45": 45,
    "arc-135": 135,
    "arc-225": 225,
    "arc-315": 315,
}
DIMS = {"Ant4": 31, "Ant6": 39, "HalfCheetah": 20}
ACTS = {"Ant4": 8, "Ant6": 12, "HalfCheetah": 6}


def make(domain: str, task: str = "arc-0", **kw):
    return DOMAINS[domain].make(task, **kw)


# -- registration and the task table ---------------------------------------------------------
def test_tasks_table():
    a2a, a2c = TASKS["M-A2A"], TASKS["M-A2C"]
    assert (a2a.expert, a2a.agent) == ("Ant6", "Ant4")
    assert (a2c.expert, a2c.agent) == ("Ant4", "HalfCheetah")
    for t in (a2a, a2c):
        assert t.splits == {
            "proxy-0": "arc-0",
            "proxy-1": "arc-90",
            "proxy-2": "arc-180",
            "proxy-3": "arc-270",
            "inference-0": "arc-45",
            "inference-1": "arc-135",
            "inference-2": "arc-225",
            "inference-3": "arc-315",
        }
    detours = {f"detour-{a}" for a in (45, 135, 225, 315)}
    overshoots = {f"overshoot-{a}" for a in (45, 135, 225, 315)}
    for d in LOCO_DOMAINS:
        assert DOMAINS[d].family == "locomotion"
        assert set(DOMAINS[d].tasks) == set(ARC_ANGLES) | overshoots | (detours if d != "HalfCheetah" else set())
    v1 = TASKS["M-A2A-v1"]
    assert (v1.env_id, v1.expert, v1.agent, v1.proxy) == ("xDIO/M-A2A-v1", "Ant6", "Ant4", a2a.proxy)
    assert list(v1.inference.values()) == sorted(detours, key=lambda t: int(t.split("-")[1]))
    from xdio_bench.evaluation.bco import default_config, task_config

    # plain BCO: pace matching measured not to help (docs/headroom.md)
    assert task_config(v1) == task_config(a2a) == default_config("locomotion") and not task_config(v1).match_pace


@pytest.mark.parametrize("domain", LOCO_DOMAINS)
def test_state_layout(domain):
    env = make(domain, "arc-45")
    obs, _ = env.reset(seed=0)
    ss = env.state_structure
    assert obs.shape == (DIMS[domain],) == env.observation_space.shape
    assert ss.dim == DIMS[domain] and ss.body == slice(0, DIMS[domain] - 2)
    assert ss.goal == slice(DIMS[domain] - 2, DIMS[domain])
    assert ss.names[-2:] == ("x_goal", "y_goal")
    assert env.action_space.shape == (ACTS[domain],)
    np.testing.assert_array_equal(obs[ss.goal], [0.0, 0.0])
    nq, nv = env.model.nq, env.model.nv
    np.testing.assert_array_equal(obs[:nq], env.data.qpos)
    np.testing.assert_array_equal(obs[nq : nq + nv], env.data.qvel)
    if domain == "HalfCheetah":
        assert ss.names[:3] == ("rootx", "rootz", "rooty") and len(ss.names) == 20
    else:
        n = ACTS[domain]  # joints
        assert ss.names[:7] == ("torso_x", "torso_y", "torso_z", "quat_w", "quat_x", "quat_y", "quat_z")
        assert len([s for s in ss.names if s.startswith(("hip_", "ankle_"))]) == n
        assert ss.names[7 + n : 13 + n] == ("vel_x", "vel_y", "vel_z", "angvel_x", "angvel_y", "angvel_z")
    env.close()


def test_ant6_adds_two_legs_with_the_same_ranges():
    a4, a6 = make("Ant4"), make("Ant6")
    assert a6.model.nu == 12 and a6.model.nq == 19
    r4 = {a4.model.joint(j).name: tuple(np.round(a4.model.jnt_range[j], 6)) for j in range(1, a4.model.njnt)}
    r6 = {a6.model.joint(j).name: tuple(np.round(a6.model.jnt_range[j], 6)) for j in range(1, a6.model.njnt)}
    assert {k: v for k, v in r6.items() if k in r4} == r4
    hip, ankle = r4["hip_1"], r4["ankle_1"]
    assert r6["hip_5"] == r6["hip_6"] == hip and r6["ankle_5"] == r6["ankle_6"] == ankle
    np.testing.assert_allclose(a6.model.actuator_gear[:, 0], 150.0)
    # the new hips sit on the +x and -x axes of the torso
    for k, sign in ((5, 1), (6, -1)):
        pos = a6.model.body(f"aux_{k}").pos
        assert pos[0] * sign > 0.28 and abs(pos[1]) < 1e-12


# -- starts ----------------------------------------------------------------------------------
@pytest.mark.parametrize("domain", LOCO_DOMAINS)
@pytest.mark.parametrize("task", list(ARC_ANGLES))
def test_start_on_the_arc_facing_the_centre(domain, task):
    env = make(domain, task)
    for seed in range(10):
        _, info = env.reset(seed=seed)
        xy = info["torso_xy"]
        assert abs(np.linalg.norm(xy) - 5.0) < 1e-9
        angle = math.degrees(math.atan2(xy[1], xy[0]))
        off = (angle - ARC_ANGLES[task] + 180.0) % 360.0 - 180.0
        assert abs(off) <= 1.0 + 1e-9  # a 2-degree arc centred at the task angle
        if isinstance(env, AntEnv):
            heading = env.data.xmat[1].reshape(3, 3)[:, 0]  # torso +x in the world
            to_centre = -xy / np.linalg.norm(xy)
            assert heading[:2] @ to_centre > 1.0 - 1e-9
            assert env.data.qpos[2] == 0.75
        else:
            assert env.data.qpos[0] == -5.0  # the track: the centre is at rootx = 0
    env.close()


def test_halfcheetah_state_cannot_tell_the_arcs_apart():
    obs = [make("HalfCheetah", t).reset(seed=3)[0] for t in ARC_ANGLES]
    for o in obs[1:]:
        np.testing.assert_array_equal(o, obs[0])


# -- rewards ---------------------------------------------------------------------------------
@pytest.mark.parametrize("domain", LOCO_DOMAINS)
def test_reward_terms_sum_to_the_reward(domain):
    env = make(domain, "arc-135")
    rng = np.random.default_rng(0)
    env.reset(seed=1)
    seen = set()
    for _ in range(300):
        _, reward, term, trunc, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
        terms = {k: v for k, v in info.items() if k.startswith("reward_")}
        assert set(terms) == {"reward_progress", "reward_step", "reward_ctrl", "reward_success", "reward_fall"}
        assert sum(terms.values()) == reward
        assert -env.ctrl_cost_weight <= terms["reward_ctrl"] <= 0.0
        seen.update(k for k, v in terms.items() if v != 0)
        if term or trunc:
            env.reset()
    env.close()


def _scripted(env, distances: list[float], action: float, fall_at: int | None = None) -> tuple[float, dict]:
    """Drive ``env`` along prescribed torso distances by placing the torso before each step
    (the env's own step computes every reward term); optionally tip it over at ``fall_at``."""
    env.reset(seed=0)
    a = np.full(env.action_space.shape, action)
    total, info = 0.0, {}
    for t, d in enumerate(distances, start=1):
        qpos, qvel = env.data.qpos.copy(), np.zeros(env.model.nv)
        if isinstance(env, HalfCheetahEnv):
            qpos[0] = -d
        else:
            direction = env.torso_xy() / max(np.linalg.norm(env.torso_xy()), 1e-9)
            qpos[:2] = d * direction
            qpos[2] = 0.75
            # tipped over (upside down) on the falling step, upright otherwise
            qpos[3:7] = (0.0, 1.0, 0.0, 0.0) if t == fall_at else (1.0, 0.0, 0.0, 0.0)
        env.set_state(qpos, qvel)
        _, r, term, trunc, info = env.step(a)
        total += r
        if term or trunc:
            assert t == len(distances)
            break
    return total, info


def _success_in(steps: int) -> list[float]:
    """Distances of an approach that reaches the goal (0.3 m) on step ``steps``."""
    return list(np.linspace(5.0, 0.6, steps)[1:]) + [0.3] if steps > 1 else [0.3]


@pytest.mark.parametrize("domain", ["Ant4", "HalfCheetah"])
@pytest.mark.parametrize("fast,slow", [(1, 2), (20, 21), (150, 300), (399, 400)])
def test_faster_success_beats_slower_success(domain, fast, slow):
    env = make(domain, "arc-0")
    # the faster one with the costliest controls, the slower one with free controls
    r_fast, i_fast = _scripted(env, _success_in(fast), action=1.0)
    r_slow, i_slow = _scripted(env, _success_in(slow), action=0.0)
    assert i_fast["is_success"] and i_slow["is_success"]
    assert r_fast > r_slow
    env.close()


@pytest.mark.parametrize("domain", ["Ant4", "Ant6"])
def test_any_fall_returns_less_than_any_success(domain):
    env = make(domain, "arc-0")
    M = env.max_episode_steps
    # the worst success: on the last step, full controls all the way
    worst_success, info = _scripted(env, _success_in(M), action=1.0)
    assert info["is_success"]
    # the best falls: as much progress as possible (even into the goal radius), free controls,
    # at the first and at the last step
    falls = []
    for dists in ([0.6], [0.3], list(np.linspace(5.0, 0.6, M)[1:]) + [0.6], _success_in(200)):
        r, info = _scripted(env, dists, action=0.0, fall_at=len(dists))
        assert info["fallen"] and not info["is_success"]
        falls.append(r)
    assert max(falls) < worst_success
    # a fall is charged the steps it forfeits at the worst per-step cost
    for fall_at in (1, 137, M):
        _, info = _scripted(env, [5.0] * fall_at, action=0.0, fall_at=fall_at)
        assert info["reward_fall"] == -(M - fall_at) * (1.0 + env.ctrl_cost_weight)
    env.close()


@pytest.mark.parametrize("domain", ["Ant4", "Ant6"])
def test_real_falls_stay_below_the_success_bound(domain):
    """Random ants fall; every fall's return is below the lowest return a success can have."""
    env = make(domain, "arc-270")
    M, c = env.max_episode_steps, env.ctrl_cost_weight
    progress_cap = (env.start_radius - env.goal_radius) / env.dt
    lowest_success = progress_cap + env.success_reward - M * (1 + c)
    rng = np.random.default_rng(0)
    n_falls = 0
    for seed in range(20):
        env.reset(seed=seed)
        total = 0.0
        while True:
            _, r, term, trunc, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
            total += r
            if term or trunc:
                break
        if info["fallen"]:
            n_falls += 1
            assert total < lowest_success
    assert n_falls > 0
    env.close()


def test_fall_termination_conditions():
    env = make("Ant4")
    env.reset(seed=0)
    for z, quat, fallen in [
        (0.75, (1, 0, 0, 0), False),
        (0.1, (1, 0, 0, 0), True),
        (1.2, (1, 0, 0, 0), True),
        (0.75, (0, 1, 0, 0), True),
    ]:
        qpos = env.data.qpos.copy()
        qpos[2], qpos[3:7] = z, quat
        env.set_state(qpos, np.zeros(env.model.nv))
        assert env._fallen() == fallen


def _steady_starts(policy: str):
    """``policy``'s training config with every start facing the goal (no wide yaw)."""
    from xdio_bench.experts.training import TRAINING

    return dataclasses.replace(TRAINING[policy], wide_yaw_prob=0.0)


def test_training_height_shaping_charges_only_a_raised_torso():
    """The fine-tuning stage's ``height`` term costs ``height · (z − height_soft)`` per step above
    ``height_soft`` and nothing below; the benchmark reward in ``info`` is not changed."""
    from xdio_bench.experts.training import TrainingEnv

    def step_reward(z, height):
        env = TrainingEnv(make("Ant4"), _steady_starts("Ant4"), "ant", {"height": height, "height_soft": 0.85})
        env.reset(seed=0)
        qpos = env.unwrapped.data.qpos.copy()
        qpos[2] = z
        env.unwrapped.set_state(qpos, np.zeros(env.unwrapped.model.nv))
        _, reward, _, _, info = env.step(np.zeros(8, dtype=np.float32))
        return reward, info["reward_progress"], float(env.unwrapped.data.qpos[2])

    assert step_reward(0.6, 10.0)[0] == pytest.approx(step_reward(0.6, 0.0)[0])
    (high, prog, z), (high0, prog0, _) = step_reward(0.97, 10.0), step_reward(0.97, 0.0)
    assert prog == pytest.approx(prog0) and z > 0.85
    assert high == pytest.approx(high0 - 10.0 * (z - 0.85))


def test_training_band_ends_an_episode_inside_the_benchmark_band():
    """``z_max`` / ``up_min`` make a torso at z = 0.97 a (training) fall though the benchmark
    calls it upright; with the defaults it is not."""
    from xdio_bench.experts.training import SHAPING, TrainingEnv

    def step_at(z, shaping):
        env = TrainingEnv(make("Ant4"), _steady_starts("Ant4"), "ant", shaping)
        env.reset(seed=0)
        qpos = env.unwrapped.data.qpos.copy()
        qpos[2] = z
        env.unwrapped.set_state(qpos, np.zeros(env.unwrapped.model.nv))
        _, reward, terminated, _, info = env.step(np.zeros(8, dtype=np.float32))
        return reward, terminated, info["fallen"]

    r_default, term_default, fallen_default = step_at(0.97, {})
    r_band, term_band, fallen_band = step_at(0.97, {"z_max": 0.95})
    assert not term_default and not fallen_default
    assert term_band and not fallen_band  # the benchmark's own verdict is unchanged
    assert r_band == pytest.approx(r_default + SHAPING["fall"])


def test_training_rejects_an_unknown_shaping_key(tmp_path):
    from xdio_bench.experts.training import train

    with pytest.raises(ValueError, match="unknown shaping keys \\['hieght'\\]"):
        train("HalfCheetah", out_dir=tmp_path, total_steps=1, shaping={"hieght": 1.0})


def _small_ppo(seed):
    """A PPO of the experts' kind (tanh actor and critic, VecNormalize) on Pendulum: small and
    fast, and its checkpoint holds every kind of state a locomotion run's does. Its hidden sizes
    differ from PPO's on purpose: the export must read them off the weights."""
    import gymnasium as gym
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize
    from torch import nn

    from xdio_bench.experts.locomotion import OBS_CLIP

    venv = VecNormalize(DummyVecEnv([lambda: gym.make("Pendulum-v1")]), clip_obs=OBS_CLIP)
    arch = [32, 16]
    model = PPO(
        "MlpPolicy",
        venv,
        n_steps=64,
        batch_size=32,
        n_epochs=2,
        seed=seed,
        device="cpu",
        policy_kwargs={"net_arch": {"pi": arch, "vf": arch}, "activation_fn": nn.Tanh},
    )
    return model, venv


def test_training_checkpoint_round_trips_without_pickle(tmp_path):
    """A checkpoint is one safetensors file (no pickle): a fresh model loaded from it has the same
    networks, Adam state, normaliser statistics and step count, and snapshot's export of it acts
    like the exported live policy."""
    import torch

    from xdio_bench.experts.checkpoints import (
        CHECKPOINT_FILE,
        checkpoint_policy_state,
        export_policy,
        load_checkpoint,
        read_checkpoint,
        save_checkpoint,
    )
    from xdio_bench.experts.locomotion import load_policy

    model, venv = _small_ppo(seed=0)
    model.learn(128)
    path = tmp_path / CHECKPOINT_FILE
    save_checkpoint(model, venv, path)
    assert not path.with_name(path.name + ".tmp").exists()
    assert path.read_bytes()[:8] != b"PK\x03\x04"  # not a zip (SB3's pickling format)

    fresh, fresh_venv = _small_ppo(seed=1)
    load_checkpoint(fresh, fresh_venv, path)
    assert fresh.num_timesteps == model.num_timesteps == 128
    for (k, a), (_, b) in zip(model.policy.state_dict().items(), fresh.policy.state_dict().items()):
        assert torch.equal(a, b), k
    saved, loaded = model.policy.optimizer.state_dict(), fresh.policy.optimizer.state_dict()
    assert saved["state"].keys() == loaded["state"].keys() and saved["state"]
    for i, state in saved["state"].items():
        for name, value in state.items():
            assert torch.equal(torch.as_tensor(value), torch.as_tensor(loaded["state"][i][name])), (i, name)
    for g_saved, g_loaded in zip(saved["param_groups"], loaded["param_groups"]):
        assert list(g_saved["betas"]) == list(g_loaded["betas"]) and g_saved["eps"] == g_loaded["eps"]
    for name in ("obs_rms", "ret_rms"):
        a, b = getattr(venv, name), getattr(fresh_venv, name)
        np.testing.assert_array_equal(a.mean, b.mean)
        np.testing.assert_array_equal(a.var, b.var)
        assert a.count == b.count
    np.testing.assert_array_equal(venv.returns, fresh_venv.returns)

    tensors, header = read_checkpoint(path)
    live, restored = tmp_path / "live.safetensors", tmp_path / "restored.safetensors"
    export_policy(model.policy.state_dict(), venv.obs_rms.mean, venv.obs_rms.var, live, {})
    export_policy(
        checkpoint_policy_state(tensors),
        tensors["vecnorm/obs_rms/mean"].numpy(),
        tensors["vecnorm/obs_rms/var"].numpy(),
        restored,
        {},
    )
    assert json.loads(live.with_suffix(".json").read_text())["hidden"] == [32, 16]
    feats = np.random.default_rng(0).normal(size=(5, 3))
    net_live, net_restored = load_policy(live)[0], load_policy(restored)[0]
    for f in feats:
        np.testing.assert_array_equal(net_live.act(f), net_restored.act(f))
    with torch.no_grad():  # the exported actor is SB3's deterministic action (before clipping)
        obs = torch.as_tensor(
            np.clip((feats - venv.obs_rms.mean) / np.sqrt(venv.obs_rms.var + 1e-8), -10, 10), dtype=torch.float32
        )
        expected = model.policy.get_distribution(obs).mode().numpy()
    np.testing.assert_allclose(np.stack([net_live.act(f) for f in feats]), expected, atol=1e-5)


def test_training_resumes_from_its_checkpoint(tmp_path, monkeypatch):
    """A run stopped at its checkpoint goes on from it: a second ``train`` call with a larger
    budget starts at the saved step count, and ``snapshot`` exports that checkpoint."""
    from xdio_bench.experts import training as locomotion

    small = {
        "n_envs": 2,
        "n_steps": 32,
        "batch_size": 32,
        "n_epochs": 1,
        "checkpoint_every": 64,
        "candidates_from": 0.0,
    }
    monkeypatch.setattr(locomotion, "PPO", dataclasses.replace(locomotion.PPO, **small))
    kw = {"out_dir": tmp_path, "quick_episodes": 1, "final_candidates": 1, "final_episodes": 1, "install": False}
    logs: list[str] = []
    locomotion.train("HalfCheetah", total_steps=64, log=logs.append, **kw)
    assert not any("resumed" in m for m in logs)
    logs.clear()
    locomotion.train("HalfCheetah", total_steps=128, log=logs.append, **kw)
    assert "[HalfCheetah] resumed at 64 steps" in logs
    assert locomotion.read_checkpoint(tmp_path / locomotion.CHECKPOINT_FILE)[1]["num_timesteps"] == 128
    assert (
        locomotion.snapshot("HalfCheetah", tmp_path, quick_episodes=1, log=logs.append).name
        == "step_00000128.safetensors"
    )


def test_training_refuses_a_checkpoint_that_is_not_one(tmp_path):
    from xdio_bench.experts.training import CHECKPOINT_FILE, read_checkpoint, train

    bad = tmp_path / CHECKPOINT_FILE
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="latest.safetensors: not a readable training checkpoint"):
        read_checkpoint(bad)
    old = tmp_path / "old"
    old.mkdir()
    (old / "latest.zip").write_bytes(b"PK\x03\x04")
    with pytest.raises(ValueError, match="latest.zip: a checkpoint of an older xdio_bench"):
        train("HalfCheetah", out_dir=old, total_steps=1)


# -- experts and datasets --------------------------------------------------------------------
def _shipped_weights(domain):
    from xdio_bench.experts.locomotion import weights_path

    path = weights_path(domain)
    if not path.exists():
        pytest.skip(f"no shipped weights for {domain} yet ({path})")
    return path


def test_the_cheetahs_route_weights_are_checked_like_its_own(tmp_path, monkeypatch):
    """A flipped byte in, or a sidecar without the sha256 of, weights/HalfCheetah-routes is an
    error naming the file: it would otherwise drive the overshoots as another policy."""
    from xdio_bench.experts import locomotion

    for name in ("HalfCheetah", "HalfCheetah-routes"):
        src = _shipped_weights(name)
        shutil.copy(src, tmp_path / src.name)
        shutil.copy(src.with_suffix(".json"), tmp_path / src.with_suffix(".json").name)
    monkeypatch.setattr(locomotion, "WEIGHTS_DIR", tmp_path)
    assert locomotion.get_locomotion_expert("HalfCheetah").route_net is not None  # the intact copies load
    route = tmp_path / "HalfCheetah-routes.safetensors"
    payload = bytearray(route.read_bytes())
    payload[len(payload) - 100] ^= 0x01
    route.write_bytes(bytes(payload))
    with pytest.raises(ValueError, match=r"HalfCheetah-routes\.safetensors: sha256 does not match"):
        locomotion.get_locomotion_expert("HalfCheetah")
    meta = read_json(route.with_suffix(".json"))
    del meta["sha256"]
    route.with_suffix(".json").write_text(json.dumps(meta))
    with pytest.raises(ValueError, match="HalfCheetah-routes.json records no sha256"):
        locomotion.get_locomotion_expert("HalfCheetah")


@pytest.mark.parametrize("domain", LOCO_DOMAINS)
def test_expert_weights_are_plain_tensors_and_act(domain):
    from safetensors import safe_open

    from xdio_bench._io import read_json
    from xdio_bench.experts import get_expert

    path = _shipped_weights(domain)
    with safe_open(str(path), "pt") as f:
        keys = set(f.keys())
    assert {"obs_mean", "obs_var", "action.weight", "action.bias"} <= keys
    meta = read_json(path.with_suffix(".json"))
    assert {"training_steps", "seed", "ppo_config", "train_config"} <= set(meta)
    expert = get_expert(domain)
    env = make(domain, "arc-225")
    env.reset(seed=0)
    a = expert.act(env, np.random.default_rng(0))
    assert a.shape == env.action_space.shape and a.dtype == np.float32 and np.all(np.abs(a) <= 1)
    assert domain in expert.expert_id


def test_a_corrupted_byte_in_shipped_weights_is_an_error_naming_the_file(tmp_path, monkeypatch):
    """One flipped byte inside a tensor loads silently as another policy unless the weights are
    checked against the sha256 in their sidecar; through the CLI it is a one-line error."""
    from typer.testing import CliRunner

    from xdio_bench.cli import app
    from xdio_bench.experts import locomotion

    src = _shipped_weights("HalfCheetah")
    shutil.copy(src, tmp_path / src.name)
    shutil.copy(src.with_suffix(".json"), tmp_path / src.with_suffix(".json").name)
    monkeypatch.setattr(locomotion, "WEIGHTS_DIR", tmp_path)
    locomotion.get_locomotion_expert("HalfCheetah")  # the intact copy loads
    payload = bytearray(src.read_bytes())
    payload[len(payload) - 100] ^= 0x01  # in the last tensor's data, not the header
    (tmp_path / src.name).write_bytes(bytes(payload))
    with pytest.raises(ValueError, match=r"HalfCheetah\.safetensors: sha256 does not match"):
        locomotion.get_locomotion_expert("HalfCheetah")
    result = CliRunner().invoke(app, ["experts", "evaluate", "HalfCheetah", "--episodes", "1"])
    assert result.exit_code == 2
    assert "HalfCheetah.safetensors: sha256 does not match" in result.output
    assert "Traceback" not in result.output


def test_shipped_weights_without_a_recorded_sha256_are_refused(tmp_path, monkeypatch):
    from xdio_bench.experts import locomotion

    src = _shipped_weights("HalfCheetah")
    shutil.copy(src, tmp_path / src.name)
    meta = read_json(src.with_suffix(".json"))
    del meta["sha256"]
    (tmp_path / src.with_suffix(".json").name).write_text(json.dumps(meta))
    monkeypatch.setattr(locomotion, "WEIGHTS_DIR", tmp_path)
    with pytest.raises(ValueError, match="HalfCheetah.json records no sha256"):
        locomotion.get_locomotion_expert("HalfCheetah")


@pytest.mark.parametrize("domain", LOCO_DOMAINS)
def test_expert_reaches_the_goal(domain):
    """A smoke check of the shipped expert: 20 noisy episodes on an inference arc, at least 75 %
    successful (the bar itself, 95 % over 100 episodes per task, is the slow test below)."""
    from xdio_bench.experts import get_expert
    from xdio_bench.rollout import run_episode

    _shipped_weights(domain)
    expert = get_expert(domain)
    env = make(domain, "arc-135")
    rng = np.random.default_rng(0)
    wins = [run_episode(env, lambda obs: expert.act(env, rng), seed).success for seed in range(20)]
    assert sum(wins) >= 15


@pytest.mark.slow
@pytest.mark.parametrize("domain", LOCO_DOMAINS)
def test_expert_meets_the_bar(domain):
    """docs/specification.md §4: >= 95 % success on every task over 100 seeded episodes (with demo noise; Ant6's
    expert is its policy behind the safety filter, which alone reaches 94 % on arc-0)."""
    from xdio_bench.experts import DEMO_NOISE_STD, evaluate_expert

    _shipped_weights(domain)
    table = evaluate_expert(domain, 100, DEMO_NOISE_STD)
    assert {t: r["success_rate"] for t, r in table.items() if r["success_rate"] < 0.95} == {}


@pytest.mark.parametrize("domain", LOCO_DOMAINS)
def test_datasets_verify_and_match_the_layout(domain):
    from xdio_bench.data.builder import required_files, trajectories_per_file
    from xdio_bench.data.store import file_key, load_manifest, load_trajectories

    files = [t for d, t in required_files(domain)]
    assert (
        len(files) == {"Ant4": 16, "Ant6": 12, "HalfCheetah": 12}[domain]
    )  # + detours (M-A2A-v1), overshoots (M-A2C-v1)
    manifest = load_manifest()["files"]
    if not any(file_key(domain, t) in manifest for t in files):
        pytest.skip(f"no datasets for {domain} yet")
    for task in files:
        traj = load_trajectories(domain, task)
        assert len(traj) == trajectories_per_file(domain, task)
        for s, a in zip(traj.states, traj.actions):
            assert s.dtype == np.float32 and s.shape == (len(a) + 1, DIMS[domain])
            assert a.shape[1] == ACTS[domain] and 1 <= len(a) <= 400
            if domain == "HalfCheetah":
                assert abs(s[0, 0] + 5.0) < 1e-6 and abs(s[-1, 0]) < 0.5
            else:
                assert abs(np.linalg.norm(s[0, :2]) - 5.0) < 1e-4 and np.linalg.norm(s[-1, :2]) < 0.5


def test_ant_task_space_position_is_the_torso():
    env = make("Ant6", "arc-45")
    obs, _ = env.reset(seed=0)
    np.testing.assert_allclose(env.task_space_position(obs[env.state_structure.body])[0], env.torso_xy())


# -- Ant6's safety filter ----------------------------------------------------------------------
def _ant6_policy():
    from xdio_bench.experts.locomotion import load_policy

    net, _ = load_policy(_shipped_weights("Ant6"))
    return net


def test_the_safety_filter_predicts_the_env_exactly():
    """Its look-ahead steps a scratch MjData the way the env steps: after H predicted steps of the
    policy the scratch state equals the env's after the same H real steps, bit for bit."""
    import mujoco

    from xdio_bench.experts.locomotion import SafetyFilter, features

    net = _ant6_policy()
    env = make("Ant6", "arc-45")
    env.reset(seed=3)
    ant = env.unwrapped
    wide = SafetyFilter(horizon=15, z_max=math.inf, z_min=-math.inf, up_min=-math.inf)
    scratch = mujoco.MjData(ant.model)
    assert wide.steps_to_fall(ant, scratch, net.act(features(ant, "ant")), net) == wide.horizon + 1
    for _ in range(wide.horizon):
        env.step(net.act(features(ant, "ant")))
    np.testing.assert_array_equal(scratch.qpos, ant.data.qpos)
    np.testing.assert_array_equal(scratch.qvel, ant.data.qvel)


def test_the_safety_filter_passes_a_safe_action_and_else_takes_the_latest_fall():
    import mujoco

    from xdio_bench.experts.locomotion import features, safety_filter

    net, guard = _ant6_policy(), safety_filter("Ant6")
    env = make("Ant6", "arc-0")
    env.reset(seed=0)
    ant = env.unwrapped
    scratch = mujoco.MjData(ant.model)
    action = net.act(features(ant, "ant"))
    np.testing.assert_array_equal(guard(ant, action, net, scratch), action)  # standing: nothing to damp
    qpos, qvel = ant.data.qpos.copy(), ant.data.qvel.copy()
    qpos[2], qvel[2] = 0.9, 3.0  # flung upwards: over the band's top within the horizon whatever it does
    ant.set_state(qpos, qvel)
    action = net.act(features(ant, "ant"))
    chosen = guard(ant, action, net, scratch)
    assert any(np.array_equal(chosen, c * action) for c in guard.scales)
    latest = max(guard.steps_to_fall(ant, scratch, c * action, net) for c in guard.scales)
    assert guard.steps_to_fall(ant, scratch, chosen, net) == latest <= guard.horizon


def test_only_ant6_has_a_safety_filter_and_ant4_one_on_routes_and_their_ids_say_so():
    from xdio_bench.experts import get_expert

    for domain in LOCO_DOMAINS:
        _shipped_weights(domain)
        expert = get_expert(domain)
        assert (",filter=lookahead" in expert.expert_id) == (domain == "Ant6")
        assert ("route_filter=lookahead" in expert.expert_id) == (domain == "Ant4")
        assert "filter=" not in get_expert(domain, safety_filter=False).expert_id


def test_ant4s_route_filter_acts_only_where_there_is_a_waypoint():
    from xdio_bench.experts import get_expert

    for task, filtered in (("arc-45", False), ("detour-45", True)):
        env = make("Ant4", task)
        env.reset(seed=0)
        expert, calls = get_expert("Ant4", noise_std=0.0), []
        original = type(expert.route_safety).__call__
        try:
            type(expert.route_safety).__call__ = lambda self, *a, calls=calls: calls.append(1) or a[1]
            expert.act(env)
        finally:
            type(expert.route_safety).__call__ = original
        assert bool(calls) == filtered


def test_the_safety_filter_turns_a_bounce_of_the_policy_into_a_success():
    """Selection episode 35 of arc-90 (demo noise): the policy alone bounces out of the band's top
    (torso z 1.04); behind the filter, with the same noise draws, the ant reaches the goal."""
    from xdio_bench.experts import DEMO_NOISE_STD
    from xdio_bench.experts.locomotion import get_locomotion_expert
    from xdio_bench.rollout import run_episode
    from xdio_bench.seeding import EXPERT_SELECTION_SEED

    _shipped_weights("Ant6")
    env = make("Ant6", "arc-90")
    seed = EXPERT_SELECTION_SEED + 35
    outcome = {}
    for safety in (False, True):
        expert = get_locomotion_expert("Ant6", DEMO_NOISE_STD, safety=safety)
        rng = np.random.default_rng(seed)
        episode = run_episode(env, lambda obs, expert=expert, rng=rng: expert.act(env.unwrapped, rng), seed)
        outcome[safety] = (episode.success, float(env.unwrapped.data.qpos[2]))
    assert not outcome[False][0] and outcome[False][1] > 1.0
    assert outcome[True][0]


# -- routes: a waypoint before the goal (the v1 detours) ----------------------------------------
def _place_torso(env, xy) -> None:
    qpos, qvel = env.data.qpos.copy(), np.zeros(env.model.nv)
    qpos[:2], qpos[2], qpos[3:7] = xy, 0.75, (1.0, 0.0, 0.0, 0.0)
    env.set_state(qpos, qvel)


def test_a_detour_counts_the_goal_only_after_the_waypoint():
    env = make("Ant4", "detour-45")
    assert env.via_polar == (2.5, 60.0) and env.via_tolerance == 1.0
    np.testing.assert_allclose(env.via, 2.5 * np.array([math.cos(math.radians(105)), math.sin(math.radians(105))]))
    env.reset(seed=0)
    np.testing.assert_array_equal(env.target, env.via)  # the experts steer to the waypoint first
    zero = np.zeros(env.action_space.shape)
    _place_torso(env, [0.0, 0.0])  # straight to the goal: no success, the route still to go
    _, _, term, _, info = env.step(zero)
    assert not term and not info["is_success"] and not info["via_passed"]
    assert info["distance"] == pytest.approx(np.linalg.norm(env.torso_xy() - env.via) + 2.5)
    _place_torso(env, env.via + [0.5, 0.0])  # within 1 m of the waypoint: passed
    _, _, term, _, info = env.step(zero)
    assert info["via_passed"] and not term and info["distance"] == pytest.approx(env.goal_distance())
    np.testing.assert_array_equal(env.target, env.goal)
    _place_torso(env, [0.1, 0.0])
    _, _, term, _, info = env.step(zero)
    assert term and info["is_success"]
    env.reset(seed=1)
    assert not env.unwrapped._leg and np.array_equal(env.target, env.via)  # a new episode starts over


def test_a_detour_recomputes_its_rewards_and_progress_from_states():
    from xdio_bench.experts import get_expert
    from xdio_bench.rollout import ActorPolicy, evaluate

    env = DOMAINS["Ant4"].make("detour-135")
    # The first successful episode of a few: which episodes the expert (97-99 % on this route)
    # fails depends on the CPU's float kernels (docs/specification.md §6); seed 5 fails on an
    # AVX2-only host, succeeds on the earlier ones.
    episodes = evaluate(env, ActorPolicy(get_expert("Ant4"), env), [5, 6, 7])
    episode = next(e for e in episodes if e.success)
    assert np.linalg.norm(episode.states[:, :2] - env.unwrapped.via, axis=1).min() < 1.0
    rewards, terminated, truncated = env.unwrapped.rewards_from_states(episode.states, episode.actions)
    np.testing.assert_allclose(rewards, episode.rewards, rtol=0, atol=1e-9)
    assert terminated and not truncated
    assert env.unwrapped.episode_progress(episode.states) == 1.0
    # stopped where the waypoint is reached: the route's first leg of 4.33 m of 6.83 m is closed
    passed = int(np.flatnonzero(np.linalg.norm(episode.states[1:, :2] - env.unwrapped.via, axis=1) < 1.0)[0]) + 1
    first_leg = env.unwrapped.episode_progress(episode.states[:passed])
    assert 0.4 < first_leg < 0.6


def test_a_cheetah_waypoint_lies_on_its_track():
    env = make("HalfCheetah", "arc-45", via=(2.0, 180.0), via_tolerance=0.5)
    np.testing.assert_array_equal(env.via, [2.0])  # past the goal along the track
    env.reset(seed=0)
    assert env.distance() == pytest.approx(abs(env.data.qpos[0] - 2.0) + 2.0)
    with pytest.raises(ValueError, match="planar"):
        make("HalfCheetah", "arc-45", via=(2.5, 60.0))


def test_no_waypoint_leaves_the_v0_reward_and_features_as_they_were():
    from xdio_bench.experts.locomotion import ant_features, features

    env = make("Ant4", "arc-45")
    env.reset(seed=0)
    assert env.via is None and env.target is env.goal
    np.testing.assert_array_equal(features(env, "ant"), ant_features(env.data, env.goal))
    assert env.distance() == env.goal_distance()


def test_the_cheetahs_route_policy_drives_only_routes_and_its_absence_is_named(monkeypatch):
    from xdio_bench.experts import locomotion as loco

    expert = loco.get_locomotion_expert("HalfCheetah", noise_std=0.0)
    if expert.route_net is None:
        pytest.skip("no HalfCheetah-routes weights yet")
    assert f"route_weights={expert.route_digest[:12]}" in expert.expert_id
    for task, net in (("arc-45", expert.net), ("overshoot-45", expert.route_net)):
        env = make("HalfCheetah", task)
        env.reset(seed=0)
        np.testing.assert_array_equal(
            expert.act(env), np.clip(net.act(loco.features(env, "cheetah")), -1, 1).astype(np.float32)
        )
    bare = loco.LocomotionExpert("HalfCheetah", expert.net, expert.digest, "cheetah")
    env = make("HalfCheetah", "overshoot-45")
    env.reset(seed=0)
    with pytest.raises(FileNotFoundError, match="HalfCheetah-routes"):
        bare.act(env)


def test_route_training_mixes_overshoots_starts_past_the_goal_and_v0_runs():
    from xdio_bench.experts.training import TRAINING, TrainingEnv

    env = TrainingEnv(make("HalfCheetah", "arc-0"), TRAINING["HalfCheetah-routes"], "cheetah")
    env.reset(seed=0)
    kinds = []
    for _ in range(200):
        env.reset()
        body = env.unwrapped
        kinds.append("overshoot" if body.via is not None else ("behind" if body.data.qpos[0] > 0 else "run"))
        if body.via is not None:
            assert 1.5 <= body.via[0] <= 3.5 and body.data.qpos[0] < 0
    counts = {k: kinds.count(k) / len(kinds) for k in ("overshoot", "behind", "run")}
    assert abs(counts["overshoot"] - 0.6) < 0.1 and abs(counts["behind"] - 0.2) < 0.1


def test_m_a2c_v1_overshoots_the_goal_and_comes_back():
    v1 = TASKS["M-A2C-v1"]
    assert (v1.env_id, v1.expert, v1.agent) == ("xDIO/M-A2C-v1", "Ant4", "HalfCheetah")
    assert list(v1.inference.values()) == ["overshoot-45", "overshoot-135", "overshoot-225", "overshoot-315"]
    from xdio_bench.evaluation.bco import default_config, task_config

    # both experts take about as many steps on the overshoot: plain BCO, no pace matching
    assert task_config(v1) == default_config("locomotion") and not task_config(v1).match_pace
    ant, cheetah = v1.make("expert").unwrapped, v1.make("agent").unwrapped
    np.testing.assert_allclose(ant.via, -2.5 * np.array([math.cos(math.radians(45)), math.sin(math.radians(45))]))
    np.testing.assert_array_equal(cheetah.via, [2.5])  # past the goal along its track


@pytest.mark.parametrize("domain", LOCO_DOMAINS)
def test_the_live_and_the_recorded_rules_agree_on_every_task(domain):
    """A step's distance, fall and reward terms (computed live) and the same episode's, recomputed
    from its recorded states (``_distances``, ``_fallen_states``, ``rewards_from_states``), agree
    on every task of the body, waypoints and falls included (random actions)."""
    for task in DOMAINS[domain].tasks:
        env = make(domain, task)
        obs, _ = env.reset(seed=3)
        env.action_space.seed(3)
        states, actions, rewards, distances, falls = [obs], [], [], [env.distance()], [False]
        for _ in range(80):
            action = env.action_space.sample()
            obs, reward, terminated, truncated, info = env.step(action)
            assert reward == sum(v for k, v in info.items() if k.startswith("reward_"))
            for record, value in zip(
                (states, actions, rewards, distances, falls), (obs, action, reward, info["distance"], info["fallen"])
            ):
                record.append(value)
            if terminated or truncated:
                break
        states = np.array(states)
        np.testing.assert_allclose(env._distances(states), distances, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(env._fallen_states(states), falls)
        recomputed, terminated_again, truncated_again = env.rewards_from_states(states, np.array(actions))
        np.testing.assert_allclose(recomputed, rewards, rtol=0, atol=1e-9)
        assert (terminated_again, truncated_again) == (terminated, truncated and not terminated)


def test_every_policy_a_domain_names_has_its_training_row_and_nothing_else_does():
    from xdio_bench.experts.training import TRAINING, policy_body

    named = {p for d in DOMAINS.values() for p in (d.expert.policy, d.expert.route_policy) if p is not None}
    assert set(TRAINING) == named
    assert policy_body("HalfCheetah-routes") == ("HalfCheetah", True) and policy_body("Ant6") == ("Ant6", False)
    with pytest.raises(ValueError, match="no PPO policy 'Reacher2'"):
        policy_body("Reacher2")
