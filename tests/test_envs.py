"""One battery over every registered id: Gymnasium's checker, exact determinism, reward terms."""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import xdio_bench  # noqa: F401  (registers the ids)
from tests.conftest import all_env_configs, config_id

CONFIGS = all_env_configs()


def test_the_registry_holds_exactly_the_tables_ids_and_the_battery_builds_each():
    from xdio_bench.tasks import DOMAINS, TASKS

    registered = {i for i in gymnasium.registry if i.startswith("xDIO/")}
    assert registered == {t.env_id for t in TASKS.values()} | {d.env_id for d in DOMAINS.values()}
    assert {c[0] for c in CONFIGS} == registered
    tasks = {t.env_id: t for t in TASKS.values()}
    domains = {d.env_id: d for d in DOMAINS.values()}

    def pair(env_id: str, kw: dict) -> tuple[str, str]:  # the (domain, domain task) a config builds
        if env_id in tasks:
            return tasks[env_id].domain(kw["domain"]).name, tasks[env_id].domain_task(kw["task"])
        return domains[env_id].name, kw.get("task", next(iter(domains[env_id].tasks)))

    built = [pair(*c) for c in CONFIGS]
    assert len(built) == len(set(built)) == sum(len(d.tasks) for d in DOMAINS.values())  # each pair once


@pytest.mark.parametrize("config", CONFIGS, ids=config_id)
def test_check_env(config):
    env_id, kwargs = config
    env = gymnasium.make(env_id, **kwargs)
    # The render check re-creates the env in every render mode, which aborts without a display.
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def _rollout(env_id: str, kwargs: dict, seed: int, steps: int = 300):
    env = gymnasium.make(env_id, **kwargs)
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    trace = [obs]
    episode = 0
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        trace.append(np.concatenate([obs, [reward, terminated, truncated]]))
        if terminated or truncated:
            episode += 1
            obs, _ = env.reset(seed=seed + episode)
            trace.append(obs)
    env.close()
    return trace


@pytest.mark.parametrize("config", CONFIGS, ids=config_id)
def test_same_seed_same_rollout(config):
    env_id, kwargs = config
    a, b = _rollout(env_id, kwargs, seed=7), _rollout(env_id, kwargs, seed=7)
    assert len(a) == len(b)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    c = _rollout(env_id, kwargs, seed=8)
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


@pytest.mark.parametrize("config", CONFIGS, ids=config_id)
def test_reward_terms_sum_to_reward_and_state_structure(config):
    env_id, kwargs = config
    env = gymnasium.make(env_id, **kwargs)
    structure = env.unwrapped.state_structure
    obs, _ = env.reset(seed=0)
    assert obs.shape == (structure.dim,) == env.observation_space.shape
    assert structure.body.stop == structure.goal.start and structure.goal.stop == structure.dim
    assert structure.goal.stop - structure.goal.start == 2
    env.action_space.seed(0)
    for _ in range(50):
        # Out-of-range actions too: the env clips them and the terms must still add up.
        obs, reward, terminated, truncated, info = env.step(2.0 * env.action_space.sample())
        terms = {k: v for k, v in info.items() if k.startswith("reward_")}
        assert terms, "an xDIO env returns its reward terms in info"
        assert sum(terms.values()) == pytest.approx(reward, abs=1e-12)
        if terminated or truncated:
            obs, _ = env.reset()
    env.close()


def test_mujoco_warnings_write_no_log_file(tmp_path, monkeypatch):
    """A MuJoCo warning (here: a NaN position) goes to a Python handler (ours, a RuntimeWarning,
    unless dm_control's absl logging installed its own first) and writes no MUJOCO_LOG.TXT
    into the working directory."""
    import mujoco

    import xdio_bench.envs.base  # noqa: F401  (installs the handler)

    monkeypatch.chdir(tmp_path)
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><joint/><geom size='0.1'/></body></worldbody></mujoco>"
    )
    data = mujoco.MjData(model)
    data.qpos[:] = float("nan")
    assert mujoco.get_mju_user_warning() is not None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        mujoco.mj_step(model, data)
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
