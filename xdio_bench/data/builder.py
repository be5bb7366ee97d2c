"""Regenerating the fixed datasets and reference returns from their recorded seeds (docs/specification.md §4).

``xdio-bench data build DOMAIN`` calls :func:`build_domain`. The same seed reproduces a file byte
for byte on the same platform (same numpy, MuJoCo and zlib): episodes are seeded through one
``SeedSequence`` per file, and :func:`xdio_bench._io.npz_bytes` writes no timestamps.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import numpy as np

import xdio_bench
from xdio_bench._io import atomic_write_bytes, atomic_write_json, npz_bytes, read_json, sha256_bytes, sha256_file
from xdio_bench.data.store import MANIFEST, REFERENCES, data_root, file_key, load_manifest, required_files
from xdio_bench.experts import get_expert
from xdio_bench.rollout import ActorPolicy, RandomPolicy, evaluate, run_episode
from xdio_bench.seeding import REFERENCE_SEED, cpu_capability, cpu_identity, dataset_seed, host_label, reference_seeds
from xdio_bench.tasks import DEMOS_PER_FILE, TASKS, get_domain

N_REFERENCE_EPISODES = 100
MAX_ATTEMPT_FACTOR = 3  # give up when fewer than 1 in 3 demonstrations succeed


def trajectories_per_file(domain: str, task: str) -> int:
    """How many successful demonstrations the file of ``domain``'s ``task`` holds (its expert's
    ``demos``, in the domain's row). On one host a larger count keeps a smaller one's demos as its
    first ones: a file's episode seeds are the children of one ``SeedSequence``, drawn in order."""
    return get_domain(domain).expert.demos_per_file(task)


Progress = Callable[[str, int, int], None]


def generate(
    domain: str, task: str, seed: int, n_trajectories: int = DEMOS_PER_FILE, progress: Progress | None = None
) -> tuple[bytes, dict[str, Any]]:
    """``n_trajectories`` successful expert episodes of ``task`` in ``domain``, as npz bytes."""
    env = get_domain(domain).make(task)
    expert = get_expert(domain)
    children = np.random.SeedSequence(seed).spawn(n_trajectories * MAX_ATTEMPT_FACTOR)
    kept = []
    attempts = 0
    for child in children:
        if len(kept) == n_trajectories:
            break
        attempts += 1
        noise = np.random.default_rng(child)
        reset_seed = int(child.generate_state(1)[0] & 0x7FFFFFFF)
        episode = run_episode(env, _acting(expert, env, noise), reset_seed)
        if episode.success:
            kept.append(episode)
            if progress:
                progress(f"{domain}/{task}", len(kept), n_trajectories)
    env.close()
    if len(kept) < n_trajectories:
        raise RuntimeError(
            f"{domain}/{task}: only {len(kept)} of {attempts} expert episodes "
            f"succeeded; the expert does not meet its bar"
        )
    lengths = np.array([e.length for e in kept], dtype=np.int64)
    payload = npz_bytes(
        {
            "states": np.concatenate([e.states for e in kept]).astype(np.float32),
            "actions": np.concatenate([e.actions for e in kept]).astype(np.float32),
            "lengths": lengths,
        }
    )
    spec = get_domain(domain)
    entry = {
        "sha256": sha256_bytes(payload),
        "bytes": len(payload),
        "domain": domain,
        "task": task,
        "env_id": spec.env_id,
        "env_version": spec.version,
        "seed": int(seed),
        "expert_id": expert.expert_id,
        "package_version": xdio_bench.__version__,
        # a PPO expert's episodes differ between hosts (vector unit, CPU; docs/specification.md
        # §6): what `data build --check` names when a file does not come back
        "cpu_capability": cpu_capability(),
        **dict(zip(("cpu_vendor", "cpu_model"), cpu_identity())),
        "n_trajectories": len(kept),
        "attempts": attempts,
        "length_mean": float(lengths.mean()),
        "length_min": int(lengths.min()),
        "length_max": int(lengths.max()),
        "dtype": "float32",
    }
    return payload, entry


@contextlib.contextmanager
def _locked(path: Path):
    """An exclusive lock beside ``path``: two builds of different domains may run side by side,
    and each read-modify-write of the shared manifest must see the other's entries."""
    try:
        import fcntl
    except ImportError:  # no fcntl (Windows): run one build at a time
        yield
        return
    with open(path.with_name(f".{path.name}.lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def _setter(section: str, key: str, value: Any) -> Callable[[dict], None]:
    """An update of a JSON table: ``table[section][key] = value``."""

    def update(table: dict) -> None:
        table[section][key] = value

    return update


def _acting(expert: Any, env: Any, noise: np.random.Generator) -> Callable[[Any], np.ndarray]:
    """The expert as a policy of ``env``, drawing its action noise from ``noise``."""
    return lambda obs: expert.act(env.unwrapped, noise)


def _update_json(path: Path, update: Callable[[dict], None], default: dict) -> None:
    with _locked(path):
        table = read_json(path) if path.exists() else default
        update(table)
        atomic_write_json(path, table)


def build_files(
    pairs: Iterable[tuple[str, str]], root: Path | None = None, progress: Progress | None = None
) -> dict[str, dict[str, Any]]:
    """Regenerate the given (domain, task) files under ``root``; each is written atomically and
    entered into the manifest as soon as it is done, so an interrupted build loses nothing."""
    root = root or data_root()
    written = {}
    for domain, task in pairs:
        payload, entry = generate(
            domain, task, dataset_seed(domain, task), trajectories_per_file(domain, task), progress=progress
        )
        key = file_key(domain, task)
        atomic_write_bytes(root / key, payload)
        _update_json(
            root / MANIFEST,
            _setter("files", key, entry),
            {"format": "xdio-bench-manifest-v1", "files": {}},
        )
        written[key] = entry
    return written


def check_files(
    pairs: Iterable[tuple[str, str]], root: Path | None = None, progress: Progress | None = None
) -> dict[str, str]:
    """Regenerate the given (domain, task) files in memory from their recorded seeds; return the
    keys whose sha256 differs from the manifest's, each with the build host its entry records
    (``seeding.host_label``: "a host not recorded" for files built before entries held it; empty:
    they reproduce byte for byte)."""
    manifest = load_manifest(root)
    mismatched = {}
    for domain, task in pairs:
        recorded = manifest["files"][file_key(domain, task)]
        _, entry = generate(domain, task, recorded["seed"], recorded["n_trajectories"], progress=progress)
        if entry["sha256"] != recorded["sha256"]:
            mismatched[file_key(domain, task)] = host_label(recorded)  # a malformed field shown as is
    return mismatched


def reference_returns(task_name: str, split: str) -> dict[str, Any]:
    """Random-policy and expert mean returns in the agent domain of ``task_name`` on ``split``,
    over ``N_REFERENCE_EPISODES`` seeded episodes. The expert is the demonstrator itself (with its
    demonstration noise, unfiltered), so that 1.0 means "as good as the demonstrations"."""
    task = TASKS[task_name]
    env = task.make(domain="agent", task=split)
    expert = get_expert(task.agent)
    out: dict[str, Any] = {
        "agent_domain": task.agent,
        "domain_task": task.domain_task(split),
        "n_episodes": N_REFERENCE_EPISODES,
        "seed": REFERENCE_SEED,
    }
    for name, policy in (("random", RandomPolicy(env)), ("expert", ActorPolicy(expert, env))):
        episodes = evaluate(env, policy, reference_seeds(N_REFERENCE_EPISODES))
        returns, successes = [e.episode_return for e in episodes], [e.success for e in episodes]
        out[name] = {
            "mean_return": float(np.mean(returns)),
            "std_return": float(np.std(returns)),
            "success_rate": float(np.mean(successes)),
        }
    env.close()
    return out


def build_references(task_names: Iterable[str], root: Path | None = None) -> None:
    root = root or data_root()
    for name in task_names:
        refs = {split: reference_returns(name, split) for split in TASKS[name].inference_splits}
        _update_json(
            root / REFERENCES,
            _setter("tasks", TASKS[name].env_id, refs),
            {"format": "xdio-bench-references-v1", "tasks": {}},
        )
        pin_references(root)


def pin_references(root: Path | None = None) -> None:
    """Record references.json's sha256 and size in the manifest (what ``load_references`` checks)."""
    root = root or data_root()
    path = root / REFERENCES
    pin = {"sha256": sha256_file(path), "bytes": path.stat().st_size}
    _update_json(
        root / MANIFEST, lambda m: m.__setitem__("references", pin), {"format": "xdio-bench-manifest-v1", "files": {}}
    )


def build_domain(
    domain: str, root: Path | None = None, progress: Progress | None = None, tasks: Iterable[str] | None = None
) -> None:
    """Rebuild every file of ``domain`` (only those of ``tasks``, its domain tasks, if given)
    and the references of the cross-domain tasks it is the agent of (those using ``tasks``);
    a task it is the expert of gets its references built where it has none yet (a new dial
    level: its agent's references are computed once, with that task)."""
    get_domain(domain)  # a clear error for an unknown name
    only = set(tasks) if tasks else None
    build_files([p for p in required_files(domain) if only is None or p[1] in only], root, progress)
    root = root or data_root()
    present = read_json(root / REFERENCES)["tasks"] if (root / REFERENCES).exists() else {}
    build_references(
        [
            t.key
            for t in TASKS.values()
            if (t.agent == domain or (t.expert == domain and t.env_id not in present))
            and (only is None or only & set(t.splits.values()))
        ],
        root,
    )
