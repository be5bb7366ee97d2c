"""Export the shipped datasets in the field's format: one Minari dataset per (domain, task) file.

``xdio-bench data export-minari DIR`` calls :func:`export_minari`. Each dataset is named
``xdio/<domain>/<task>-v<env version>`` (lower case: ``xdio/reacher2/wall-e-v0``) and carries

* the env spec of its domain id on its task (``gymnasium.make("xDIO/Reacher2-v0", task="wall-E")``),
  so ``dataset.recover_environment()`` rebuilds the env the demonstrations were recorded in;
* the benchmark's reference returns as Minari's ``ref_min_score`` (random policy) and
  ``ref_max_score`` (expert), where the file is an inference task of some cross-domain task's
  agent domain (the only files the benchmark scores): ``minari.get_normalized_score`` is then the
  benchmark's normalised score;
* the file's manifest entry under ``xdio_*`` keys (sha256, generator seed, expert id, versions).

The shipped files hold states and applied actions, not rewards: the rewards (and each episode's
termination) are recomputed from them by the env's ``rewards_from_states``, which reproduces what
``step`` returned up to the float32 precision of the stored states (``tests/test_export.py``).
Minari writes under ``DIR`` only: its data root (``MINARI_DATASETS_PATH``) points there while
exporting. Needs the optional extra: ``pip install xdio-bench[minari]``.
"""

from __future__ import annotations

import contextlib
import os
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

import xdio_bench
from xdio_bench._io import sha256_file
from xdio_bench.data.store import MANIFEST, data_root, load_manifest, load_references, load_trajectories
from xdio_bench.tasks import TASKS, get_domain

MINARI_ROOT_VAR = "MINARI_DATASETS_PATH"
NAMESPACE = "xdio"


class ExportError(ValueError):
    """Minari is missing, or a dataset to write exists already."""


def _minari() -> Any:
    try:
        import minari
    except ImportError:
        raise ExportError("Minari is not installed: pip install 'xdio-bench[minari]'") from None
    return minari


@contextlib.contextmanager
def minari_root(path: Path) -> Iterator[Path]:
    """Point Minari's data root at ``path`` for the duration (it reads the variable per call)."""
    path = Path(path).resolve()
    path.mkdir(parents=True, exist_ok=True)
    previous = os.environ.get(MINARI_ROOT_VAR)
    os.environ[MINARI_ROOT_VAR] = str(path)
    try:
        yield path
    finally:
        if previous is None:
            os.environ.pop(MINARI_ROOT_VAR, None)
        else:
            os.environ[MINARI_ROOT_VAR] = previous


def minari_dataset_id(domain: str, task: str) -> str:
    """``xdio/<domain>/<task>-v<version>`` in lower case, e.g. ``xdio/reacher2/wall-e-v0``."""
    return f"{NAMESPACE}/{domain.lower()}/{task.lower()}-v{get_domain(domain).version}"


def reference_scores(domain: str, task: str, root: Path | None = None) -> dict[str, Any] | None:
    """The random and expert reference returns of a file, or None if no task scores on it.

    A file is scored where its domain is some task's agent domain and its task one of that task's
    inference tasks; several tasks may share it (Reacher2's corners), and then their references
    are the same episodes of the same env and must agree.
    """
    references = load_references(root)["tasks"]
    found = []
    for t in TASKS.values():
        if t.agent != domain or t.env_id not in references:
            continue
        for split, domain_task in t.inference.items():
            if domain_task == task and split in references[t.env_id]:
                ref = references[t.env_id][split]
                found.append((t.env_id, split, ref["random"]["mean_return"], ref["expert"]["mean_return"]))
    if not found:
        return None
    low, high = found[0][2], found[0][3]
    if any(not (np.isclose(r, low) and np.isclose(e, high)) for _, _, r, e in found):
        raise ExportError(f"{domain}/{task}: the reference returns of {[f[:2] for f in found]} disagree")
    return {
        "ref_min_score": float(low),
        "ref_max_score": float(high),
        "tasks": [f"{task_id}:{split}" for task_id, split, _, _ in found],
    }


def episode_buffers(domain: str, task: str, root: Path | None = None) -> list[Any]:
    """Minari ``EpisodeBuffer`` s of a shipped file: its states (as float64, the observation
    space's dtype; the float32 values exactly), its actions, and the recomputed rewards."""
    from minari.data_collector import EpisodeBuffer

    trajectories = load_trajectories(domain, task, root)
    env = get_domain(domain).make(task)
    buffers = []
    for i, (states, actions) in enumerate(zip(trajectories.states, trajectories.actions)):
        rewards, terminated, truncated = env.rewards_from_states(states, actions)
        n = len(actions)
        buffers.append(
            EpisodeBuffer(
                id=i,
                observations=states.astype(np.float64),
                actions=actions.copy(),
                rewards=rewards.tolist(),
                terminations=[False] * (n - 1) + [terminated],
                truncations=[False] * (n - 1) + [truncated],
            )
        )
    env.close()
    return buffers


def export_file(domain: str, task: str, root: Path | None = None) -> Any:
    """Write one file as a Minari dataset under the current Minari data root; return it."""
    import gymnasium

    minari = _minari()
    root = root or data_root()
    dataset_id = minari_dataset_id(domain, task)
    entry = load_manifest(root)["files"][f"{domain}/{task}.npz"]
    refs = reference_scores(domain, task, root)
    env = gymnasium.make(get_domain(domain).env_id, task=task)
    with warnings.catch_warnings():
        # Minari asks for a code permalink and an e-mail address; the metadata says where the
        # data comes from instead (package version, manifest hash).
        warnings.filterwarnings("ignore", message=r"`(code_permalink|author_email)` is set to None")
        dataset = minari.create_dataset_from_buffers(
            dataset_id=dataset_id,
            buffer=episode_buffers(domain, task, root),
            env=env,
            eval_env=env,
            algorithm_name=entry["expert_id"],
            author="xdio_bench",
            description=(
                f"xDIO benchmark demonstrations of {domain} on {task}: {entry['n_trajectories']} "
                f"successful expert episodes, states and applied actions as shipped (xdio-bench "
                f"{xdio_bench.__version__}, {domain}/{task}.npz); rewards recomputed from them."
            ),
            ref_min_score=refs["ref_min_score"] if refs else None,
            ref_max_score=refs["ref_max_score"] if refs else None,
            requirements=[f"xdio-bench=={xdio_bench.__version__}"],
        )
    env.close()
    dataset.storage.update_metadata(
        {
            "xdio_file": f"{domain}/{task}.npz",
            "xdio_sha256": entry["sha256"],
            "xdio_manifest_sha256": sha256_file(root / MANIFEST),
            "xdio_generator_seed": int(entry["seed"]),
            "xdio_expert_id": entry["expert_id"],
            "xdio_env_id": entry["env_id"],
            "xdio_env_version": int(entry["env_version"]),
            "xdio_package_version": entry["package_version"],
            "xdio_reference_tasks": refs["tasks"] if refs else [],
            "xdio_rewards": "recomputed from the stored states and actions (env.rewards_from_states)",
        }
    )
    return dataset


def export_minari(
    out: Path, domains: list[str] | None = None, root: Path | None = None, progress: Callable[[str], None] | None = None
) -> list[str]:
    """Export every shipped file (or those of ``domains``) as Minari datasets under ``out``;
    return their ids. Refuses to overwrite a dataset that exists there already."""
    _minari()
    root = root or data_root()
    keys = sorted(load_manifest(root)["files"])
    if domains:
        for d in domains:
            get_domain(d)
        keys = [k for k in keys if k.split("/")[0] in domains]
    pairs = [tuple(k[: -len(".npz")].split("/")) for k in keys]
    ids = []
    with minari_root(out) as path:
        for domain, task in pairs:
            dataset_id = minari_dataset_id(domain, task)
            if (path / dataset_id).exists():
                raise ExportError(
                    f"{path / dataset_id}: a Minari dataset exists there already "
                    "(Minari never overwrites one); export into another folder"
                )
        for domain, task in pairs:
            export_file(domain, task, root)
            ids.append(minari_dataset_id(domain, task))
            if progress:
                progress(ids[-1])
    return ids
