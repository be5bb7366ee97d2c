"""Inverse dynamics models stored on disk, shared by every run (method, task, process) that needs one.

An inverse model I_A depends only on the agent domain, the seed, the BCO budgets it is fitted
with and the code and libraries that explore and fit it — not on the method or the task's
expert side. Every method of a (task, seed), and every reacher task of a seed, would otherwise
repeat the same exploration and fit in its own process (a third of a reacher run, more of a
locomotion one). A sweep therefore keeps them in its run store, ``STORE/inverse/<agent>/
seed-<n>-<key hash>.safetensors``: the network's tensors (safetensors; nothing is unpickled) and,
in the header, the key it was fitted under and a sha256 of its tensors.

The key holds everything the fitted weights are a function of: agent domain, exploration task,
seed, the BCO budgets, a digest of the package's source files that explore and fit (envs,
tasks, rollout, BCO, seeding, the protocol) and the versions of torch, numpy, MuJoCo and
Gymnasium and the CPU architecture. A model fitted under another key is another file, so a
stale one is never used. Loading one gives the same weights bit for bit as fitting it (tested:
the same per-episode returns either way). The exploration data are not stored (200 000
locomotion transitions are ~100 MB); only BCO(α) reads them, and it re-explores, which is
deterministic (``InverseModel.transitions``).

Writes are atomic (temp file + ``os.replace``): processes computing the same model at once each
write a whole, identical file and the last one stays; a reader never sees half a file. A file
that does not read back (truncated, edited, another key's) is reported in one line naming it and
fitted again, then replaced.
"""

from __future__ import annotations

import functools
import hashlib
import json
import platform
import sys
from pathlib import Path
from typing import Any

import numpy as np

from xdio_bench._io import atomic_write_bytes

FORMAT = "xdio-bench-inverse-v1"
_META = "xdio_bench_inverse"

# Source files (relative to the package) whose change may change an inverse model's weights.
_SOURCES = ("envs", "tasks.py", "rollout.py", "seeding.py", "evaluation/bco.py", "evaluation/protocol.py")


class InverseStoreError(ValueError):
    """A stored inverse model that cannot be used (unreadable, altered, or another key's)."""


class InverseStoreWarning(UserWarning):
    """A stored inverse model was unusable (the message names the file) and is fitted again."""


@functools.lru_cache(maxsize=1)
def code_digest() -> str:
    """sha256 over the package files that explore and fit an inverse model (paths and bytes)."""
    root = Path(__file__).resolve().parent.parent
    h = hashlib.sha256()
    for entry in _SOURCES:
        path = root / entry
        files = (
            sorted(p for p in path.rglob("*") if p.is_file() and p.suffix in (".py", ".xml"))
            if path.is_dir()
            else [path]
        )
        for f in files:
            h.update(str(f.relative_to(root)).encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()


@functools.lru_cache(maxsize=1)
def _environment() -> dict[str, str]:
    import gymnasium
    import mujoco
    import torch

    from xdio_bench.seeding import cpu_capability, cpu_identity

    return {
        "torch": torch.__version__,
        "numpy": np.__version__,
        "mujoco": mujoco.__version__,
        "gymnasium": gymnasium.__version__,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "byteorder": sys.byteorder,
        "cpu_capability": cpu_capability(),
        "cpu": list(cpu_identity()),
    }


def inverse_key(agent: str, explore_task: str, seed: int, config: Any) -> dict[str, Any]:
    """Everything an inverse model's weights depend on (``config``: a BCOConfig)."""
    return {
        "format": FORMAT,
        "agent": agent,
        "explore_task": explore_task,
        "seed": int(seed),
        "bco": {
            "exploration_steps": config.exploration_steps,
            "inverse_hidden": list(config.inverse_hidden),
            "inverse_steps": config.inverse_steps,
            "learning_rate": config.learning_rate,
            "batch_size": config.batch_size,
        },
        "code": code_digest(),
        "environment": _environment(),
    }


def key_hash(key: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()


def inverse_path(root: str | Path, key: dict[str, Any]) -> Path:
    return Path(root) / key["agent"] / f"seed-{key['seed']}-{key_hash(key)[:16]}.safetensors"


def _digest(tensors: dict[str, Any]) -> str:
    h = hashlib.sha256()
    for name in sorted(tensors):
        t = tensors[name].contiguous()
        h.update(name.encode() + b"\0" + str(t.dtype).encode() + str(tuple(t.shape)).encode() + t.numpy().tobytes())
    return h.hexdigest()


def save_inverse(path: Path, key: dict[str, Any], state: dict[str, Any], meta: dict[str, Any]) -> None:
    """Write a model's ``state_dict`` (torch tensors), its key and ``meta`` (JSON-able), atomically."""
    from safetensors.torch import save

    tensors = {k: v.detach().clone().contiguous() for k, v in state.items()}
    header = {"key": key, "meta": meta, "sha256": _digest(tensors)}
    atomic_write_bytes(path, save(tensors, metadata={_META: json.dumps(header, sort_keys=True)}))


def load_inverse(path: Path, key: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """The tensors and ``meta`` of a stored model; InverseStoreError (naming the file) if it is
    unreadable, fitted under another key, or its tensors are not the ones it was written with."""
    from safetensors.torch import load

    try:
        payload = path.read_bytes()
        tensors = load(payload)
        # The header from the same bytes (safetensors: u64 little-endian length, then JSON), so
        # a file replaced between two opens cannot pair one file's tensors with another's key.
        n = int.from_bytes(payload[:8], "little")
        header = json.loads(json.loads(payload[8 : 8 + n])["__metadata__"][_META])
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as err:  # safetensors raises its own errors, and pyo3 panics (BaseException), on bad bytes
        raise InverseStoreError(
            f"{path}: not a readable stored inverse model ({type(err).__name__}: {' '.join(str(err).split())[:200]})"
        ) from None
    if not isinstance(header, dict) or header.get("key") != key:
        raise InverseStoreError(f"{path}: stored under another key (not this inverse model's)")
    if header.get("sha256") != _digest(tensors):
        raise InverseStoreError(f"{path}: its tensors do not match their recorded sha256 (altered or corrupt)")
    return tensors, header.get("meta", {})
