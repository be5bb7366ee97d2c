"""Sharing the data the way the field does: serialisable specs, picklable envs, Minari.

Every check iterates over Gymnasium's registry (the ``xDIO/`` namespace), never a fixed list, so
an id added in tasks.py is covered the day it is registered.
"""

from __future__ import annotations

import pickle

import gymnasium
import numpy as np
import pytest
from typer.testing import CliRunner

import xdio_bench  # noqa: F401  (registers the ids)
from xdio_bench.cli import app
from xdio_bench.data.store import load_references, load_trajectories
from xdio_bench.evaluation.scoring import normalised_score
from xdio_bench.experts import get_expert
from xdio_bench.rollout import random_policy, run_episode
from xdio_bench.tasks import DOMAINS, TASKS

XDIO_IDS = sorted(i for i in gymnasium.registry if i.startswith("xDIO/"))
# (id, kwargs): each cross-domain id in both of its domains, each domain id as it is.
ROLES = [
    (i, {"domain": role}) if "benchmark_task" in gymnasium.spec(i).kwargs else (i, {})
    for i in XDIO_IDS
    for role in ("agent", "expert")
]
ROLES = list({(i, tuple(k.items())): (i, k) for i, k in ROLES}.values())


def role_id(case: tuple[str, dict]) -> str:
    return "-".join([case[0].split("/")[1], *case[1].values()])


def test_every_task_and_domain_id_makes_its_env():
    """``import xdio_bench`` registers one id per cross-domain task and per domain, and each id
    builds that task's agent (or that domain's) env with its state layout."""
    for task in TASKS.values():
        env = gymnasium.make(task.env_id)
        assert env.unwrapped.state_structure == task.domain("agent").make().state_structure
        env.close()
    for domain in DOMAINS.values():
        env = gymnasium.make(domain.env_id)
        assert type(env.unwrapped).__name__ == domain.entry_point.split(":")[1]
        env.close()


@pytest.mark.parametrize("case", ROLES, ids=role_id)
def test_spec_serialises_and_env_pickles(case):
    env_id, kwargs = case
    env = gymnasium.make(env_id, **kwargs)
    spec = env.spec
    assert gymnasium.envs.registration.EnvSpec.from_json(spec.to_json()) == spec
    assert pickle.loads(pickle.dumps(spec)) == spec
    copy = pickle.loads(pickle.dumps(env))
    # The copy is the same env: same state after the same seeded reset and actions.
    a, _ = env.reset(seed=3)
    b, _ = copy.reset(seed=3)
    np.testing.assert_array_equal(a, b)
    action = env.action_space.sample()
    np.testing.assert_array_equal(env.step(action)[0], copy.step(action)[0])
    # And the spec rebuilds it (what Minari's recover_environment does).
    rebuilt = gymnasium.make(spec)
    np.testing.assert_array_equal(rebuilt.reset(seed=3)[0], a)
    for e in (env, copy, rebuilt):
        e.close()


@pytest.mark.parametrize(
    "domain,task",
    [
        ("Reacher2", "corner-NE"),
        ("Reacher3", "write-C"),
        ("Reacher2ThirdPerson", "wall-N"),
        ("Ant4", "arc-45"),
        ("Ant6", "arc-0"),
        ("HalfCheetah", "arc-90"),
    ],
)
def test_rewards_from_states_reproduce_step(domain, task):
    """What the Minari export's rewards rest on: recomputed from float32 states and actions, they
    are what step() returned (expert episodes, which succeed, and random ones, which fall or time
    out), and so are the episode's termination and truncation."""
    env = DOMAINS[domain].make(task)
    expert = get_expert(domain)
    noise = np.random.default_rng(0)
    for policy in (lambda obs: expert.act(env, noise), random_policy(env, 5)):
        episode = run_episode(env, policy, 11)
        rewards, terminated, truncated = env.rewards_from_states(
            episode.states.astype(np.float32), episode.actions.astype(np.float32)
        )
        np.testing.assert_allclose(rewards, episode.rewards, atol=2e-4, rtol=0)
        assert terminated == (episode.length < env.max_episode_steps or episode.success)
        assert truncated == (not terminated)
    env.close()


@pytest.fixture(scope="module")
def minari():
    """Minari, or a skip where the optional extra is not installed (the spec tests above still run)."""
    return pytest.importorskip("minari", reason="the Minari extra is not installed (pip install xdio-bench[minari])")


def test_minari_round_trip_of_one_domain(minari, tmp_path, monkeypatch):
    from xdio_bench.data.export import export_minari, minari_root

    home = tmp_path / "home"
    monkeypatch.setenv("HOME", str(home))  # anything written into ~/.minari would land here
    out = tmp_path / "minari"
    result = CliRunner().invoke(app, ["data", "export-minari", str(out), "--domain", "Reacher2"])
    assert result.exit_code == 0, result.output
    assert not home.exists()
    references = load_references()["tasks"]
    with minari_root(out):
        ids = minari.list_local_datasets()
        assert len(ids) == 9 and "xdio/reacher2/wall-e-v0" in ids
        for task in ("wall-E", "corner-NE", "write-C"):
            dataset = minari.load_dataset(f"xdio/reacher2/{task.lower()}-v0")
            shipped = load_trajectories("Reacher2", task)
            env = DOMAINS["Reacher2"].make(task)
            assert dataset.total_episodes == len(shipped)
            assert dataset.spec.env_spec == gymnasium.make("xDIO/Reacher2-v0", task=task).spec
            meta = dataset.storage.metadata
            assert meta["xdio_sha256"] == shipped.sha256 and isinstance(meta["xdio_generator_seed"], int)
            for episode, states, actions in zip(dataset.iterate_episodes(), shipped.states, shipped.actions):
                np.testing.assert_array_equal(episode.observations, states)
                np.testing.assert_array_equal(episode.actions, actions)
                np.testing.assert_array_equal(episode.rewards, env.rewards_from_states(states, actions)[0])
                assert episode.terminations[-1] and not episode.terminations[:-1].any()
                assert not episode.truncations.any()
            env.close()
            recovered = dataset.recover_environment()
            assert recovered.unwrapped.goals.tolist() == env.goals.tolist()
        # Minari's normalised score is the benchmark's wherever the benchmark scores the file.
        dataset = minari.load_dataset("xdio/reacher2/corner-sw-v0")
        ref = references["xDIO/M-R2R-v0"]["inference-2"]
        returns = np.array([-40.0, -12.5, ref["expert"]["mean_return"], 3.0])
        ours = [normalised_score(r, ref["random"]["mean_return"], ref["expert"]["mean_return"]) for r in returns]
        np.testing.assert_allclose(minari.get_normalized_score(dataset, returns), ours, rtol=1e-12)
        with pytest.raises(ValueError):  # a proxy file: nothing scores it, no references
            minari.get_normalized_score(minari.load_dataset("xdio/reacher2/wall-e-v0"), returns)
    # Minari never overwrites: a second export into the same folder is one red line.
    again = CliRunner().invoke(app, ["data", "export-minari", str(out), "--domain", "Reacher2"], env={"COLUMNS": "300"})
    assert again.exit_code == 2 and "exists there already" in again.output
    assert export_minari  # imported for the API it documents


@pytest.mark.parametrize("case", ROLES, ids=role_id)
def test_minari_data_collector_records_every_id(minari, case, tmp_path, monkeypatch):
    env_id, kwargs = case
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path))
    env = minari.DataCollector(gymnasium.make(env_id, max_episode_steps=15, **kwargs))
    lengths = []
    for episode in range(2):
        env.reset(seed=episode)
        env.action_space.seed(episode)
        steps = 0
        while True:
            _, _, terminated, truncated, _ = env.step(env.action_space.sample())
            steps += 1
            if terminated or truncated:
                break
        lengths.append(steps)
    name = env_id.split("/")[1].lower()
    dataset = env.create_dataset(
        f"test/{name}-v0",
        eval_env=env_id,
        algorithm_name="random",
        author="tests",
        author_email="tests@example.invalid",
        code_permalink="tests/test_export.py",
        description="two short random episodes",
    )
    env.close()
    assert dataset.total_episodes == 2 and dataset.total_steps == sum(lengths)
    loaded = minari.load_dataset(f"test/{name}-v0")
    assert (
        loaded.spec.env_spec.id == env_id
        and loaded.spec.env_spec.kwargs == gymnasium.make(env_id, **kwargs).spec.kwargs
    )
    episode = next(loaded.iterate_episodes())
    assert episode.observations.shape == (lengths[0] + 1, *env.observation_space.shape)
