"""The fixed datasets: verified against their manifest, reproducible from their seeds (docs/specification.md §4)."""

from __future__ import annotations

import io

import numpy as np
import pytest

from xdio_bench.data import builder
from xdio_bench.data.store import (
    SHIPPED_ROOT,
    DatasetError,
    file_key,
    load_manifest,
    load_references,
    load_trajectories,
    verify_all,
)
from xdio_bench.seeding import cpu_capability, cpu_identity, dataset_seed
from xdio_bench.tasks import TASKS, get_domain

# Domains whose files are not built yet (none now; a domain added without data goes here, and
# `xdio-bench eval` leaves its tasks out meanwhile). Nothing else may be missing.
PENDING_DOMAINS: set[str] = set()
BUILT = [(d, t) for d, t in builder.required_files() if d not in PENDING_DOMAINS]


def test_manifest_covers_every_required_file_and_all_verify():
    manifest = load_manifest(SHIPPED_ROOT)
    missing = {(d, t) for d, t in builder.required_files() if file_key(d, t) not in manifest["files"]}
    assert {d for d, _ in missing} <= PENDING_DOMAINS
    assert all(err is None for _, err in verify_all(SHIPPED_ROOT))


@pytest.mark.parametrize("domain,task", BUILT)
def test_every_file_holds_successful_state_only_demos(domain, task):
    entry = load_manifest(SHIPPED_ROOT)["files"][file_key(domain, task)]
    for field in ("sha256", "bytes", "env_id", "env_version", "seed", "expert_id", "package_version"):
        assert field in entry
    trajectories = load_trajectories(domain, task, SHIPPED_ROOT)
    assert len(trajectories) == entry["n_trajectories"]
    structure = get_domain(domain).make(task).state_structure
    env = get_domain(domain).make(task)
    for states, actions in zip(trajectories.states, trajectories.actions):
        assert states.dtype == np.float32 and states.shape == (len(actions) + 1, structure.dim)
        assert actions.shape == (len(actions), env.action_space.shape[0])
    # Demonstrations differ from each other (reset noise and action noise).
    firsts = np.stack([s[1] for s in trajectories.states])
    assert len(np.unique(firsts, axis=0)) == len(firsts)


def test_every_shipped_demonstration_ends_at_its_goal():
    """Each file holds the builder's number of trajectories, and every one of them is a success:
    its last state's fingertip (arms) or torso (ants) is within the goal radius of its goal."""
    for domain, task in BUILT:
        trajectories = load_trajectories(domain, task, root=SHIPPED_ROOT)
        assert len(trajectories.states) == builder.trajectories_per_file(domain, task)
        env = get_domain(domain).make(task)
        if not hasattr(env, "task_space_position"):  # the cheetah's track position has no (x, y)
            continue
        last = np.stack([s[-1] for s in trajectories.states]).astype(np.float64)
        s = env.state_structure
        distance = np.linalg.norm(env.task_space_position(last[:, s.body]) - last[:, s.goal], axis=1)
        assert distance.max() < env.goal_radius * 1.01, (domain, task)


def test_flipped_byte_raises_naming_the_file(tmp_data_root):
    path = tmp_data_root / file_key("Reacher3", "wall-N")
    payload = bytearray(path.read_bytes())
    payload[len(payload) // 2] ^= 0x01
    path.write_bytes(bytes(payload))
    with pytest.raises(DatasetError, match=r"Reacher3/wall-N\.npz.*sha256"):
        load_trajectories("Reacher3", "wall-N")
    errors = dict(verify_all())
    assert errors[file_key("Reacher3", "wall-N")] is not None
    assert sum(e is not None for e in errors.values()) == 1


def test_missing_file_raises_naming_the_file(tmp_data_root):
    (tmp_data_root / file_key("Reacher2", "write-C")).unlink()
    with pytest.raises(DatasetError, match=r"Reacher2/write-C\.npz: missing"):
        load_trajectories("Reacher2", "write-C")


def test_truncated_file_raises(tmp_data_root):
    path = tmp_data_root / file_key("Reacher2", "wall-E")
    path.write_bytes(path.read_bytes()[:-10])
    with pytest.raises(DatasetError, match=r"Reacher2/wall-E\.npz: size"):
        load_trajectories("Reacher2", "wall-E")


def test_regenerating_from_the_recorded_seed_reproduces_the_bytes(tmp_data_root):
    key = file_key("Reacher2ThirdPerson", "corner-SE")
    recorded = load_manifest()["files"][key]
    original = (tmp_data_root / key).read_bytes()
    (tmp_data_root / key).unlink()
    builder.build_files([("Reacher2ThirdPerson", "corner-SE")])
    assert (tmp_data_root / key).read_bytes() == original
    rebuilt = load_manifest()["files"][key]
    # the shipped arm files were built before the manifest recorded the build host's capability
    assert rebuilt.pop("cpu_capability") == cpu_capability()
    assert (rebuilt.pop("cpu_vendor"), rebuilt.pop("cpu_model")) == cpu_identity()
    assert rebuilt == {k: v for k, v in recorded.items() if k not in ("cpu_capability", "cpu_vendor", "cpu_model")}


def test_a_larger_file_keeps_the_smaller_ones_demos_first():
    """On one host a larger build of a file extends a smaller one (episode seeds are drawn in order
    from one SeedSequence per file): M-A2A-v1's 400-demo detour files hold the 200 a build of 200
    gives on their host (an AVX2 one; the earlier 200-demo files came from another host)."""
    seed = dataset_seed("Reacher2", "corner-NE")
    small = np.load(io.BytesIO(builder.generate("Reacher2", "corner-NE", seed, 3)[0]), allow_pickle=False)
    large = np.load(io.BytesIO(builder.generate("Reacher2", "corner-NE", seed, 5)[0]), allow_pickle=False)
    assert np.array_equal(large["lengths"][:3], small["lengths"])
    n = int(small["lengths"].sum())
    assert np.array_equal(large["actions"][:n], small["actions"])
    assert np.array_equal(large["states"][: n + 3], small["states"])
    assert (
        builder.trajectories_per_file("Ant6", "detour-45") == 400
        and builder.trajectories_per_file("Ant6", "arc-0") == 200
    )


def test_expert_and_agent_domains_come_from_independent_seeds():
    seeds = [e["seed"] for e in load_manifest(SHIPPED_ROOT)["files"].values()]
    assert len(set(seeds)) == len(seeds)


def test_references_exist_for_every_inference_task_with_a_gap():
    refs = load_references(SHIPPED_ROOT)["tasks"]
    for task in TASKS.values():
        if task.agent in PENDING_DOMAINS:
            continue
        for split in task.inference_splits:
            row = refs[task.env_id][split]
            assert row["agent_domain"] == task.agent and row["n_episodes"] == 100
            assert row["expert"]["mean_return"] > row["random"]["mean_return"]


def _add_entries(path: str, prefix: str, n: int, go) -> None:
    from pathlib import Path

    go.wait()  # both workers start writing together
    for i in range(n):
        builder._update_json(
            Path(path), lambda m, i=i: m["files"].__setitem__(f"{prefix}{i}", i), {"format": "test", "files": {}}
        )


def test_concurrent_builds_keep_each_others_manifest_entries(tmp_path):
    """Two domains rebuilt side by side update one manifest: no entry may be lost."""
    import multiprocessing

    from xdio_bench._io import read_json

    path = str(tmp_path / "manifest.json")
    ctx = multiprocessing.get_context("spawn")
    go = ctx.Event()
    workers = [ctx.Process(target=_add_entries, args=(path, p, 300, go)) for p in ("a", "b")]
    for w in workers:
        w.start()
    go.set()
    for w in workers:
        w.join()
    assert all(w.exitcode == 0 for w in workers)
    assert len(read_json(path)["files"]) == 600
