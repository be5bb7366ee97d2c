"""The fixed datasets: where they live, the manifest that pins them, and the verifying loader.

Layout under the data root (``$XDIO_BENCH_DATA``, default: the files shipped in the package)::

    manifest.json            per file: sha256, bytes, env id and version, seed, expert, version;
                             under "references": the sha256 and size of references.json
    references.json          random and expert mean returns per (task, agent domain, inference task)
    <Domain>/<task>.npz      states (float32), actions (float32), lengths (int64)

Every load checks the file's size and sha256 against the manifest; nothing is unpickled. The
reference returns normalise every score, so they are pinned the same way: ``load_references``
refuses a references.json whose sha256 is not the manifest's. Results are judged against the
files shipped in the package (:data:`SHIPPED_ROOT`), never against an override root.
"""

from __future__ import annotations

import os
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from xdio_bench._io import read_json, sha256_file, sha256_json
from xdio_bench.sealing import check_unsealed

DATA_ENV_VAR = "XDIO_BENCH_DATA"
SHIPPED_ROOT = Path(__file__).parent / "files"
MANIFEST = "manifest.json"
REFERENCES = "references.json"


class DatasetError(RuntimeError):
    """A dataset file is missing, corrupted, or not the one the manifest pins."""


def data_root() -> Path:
    return Path(os.environ.get(DATA_ENV_VAR) or SHIPPED_ROOT)


def file_key(domain: str, task: str) -> str:
    return f"{domain}/{task}.npz"


def load_manifest(root: Path | None = None) -> dict[str, Any]:
    path = (root or data_root()) / MANIFEST
    if not path.exists():
        raise DatasetError(f"{path}: manifest missing (build the data with `xdio-bench data build`)")
    try:
        manifest = read_json(path)
    except ValueError as e:
        raise DatasetError(f"{path}: not valid JSON ({e})") from None
    if not isinstance(manifest, dict) or "files" not in manifest:
        raise DatasetError(f"{path}: no 'files' table")
    return manifest


def installed_hashes(root: Path | None = None) -> dict[str, str]:
    """File key -> sha256 of every dataset the manifest pins (what results are checked against)."""
    return {key: entry["sha256"] for key, entry in load_manifest(root)["files"].items()}


def verify_references(root: Path | None = None, manifest: dict[str, Any] | None = None) -> Path:
    """Check references.json against the manifest's pin (size and sha256); return its path."""
    root = root or data_root()
    manifest = manifest or load_manifest(root)
    path = root / REFERENCES
    if not path.exists():
        raise DatasetError(f"{path}: reference returns missing (`xdio-bench data build`)")
    pin = manifest.get("references")
    if not isinstance(pin, dict) or "sha256" not in pin:
        raise DatasetError(
            f"{path}: not pinned by {root / MANIFEST} (no 'references' sha256; rebuild with `xdio-bench data build`)"
        )
    size = path.stat().st_size
    if size != pin.get("bytes", size):
        raise DatasetError(
            f"{path}: size {size} B, manifest says {pin['bytes']} B (the reference returns were modified)"
        )
    digest = sha256_file(path)
    if digest != pin["sha256"]:
        raise DatasetError(
            f"{path}: sha256 {digest[:12]}… does not match the manifest's "
            f"{pin['sha256'][:12]}… (the reference returns were modified)"
        )
    return path


def load_references(root: Path | None = None) -> dict[str, Any]:
    """The reference returns, verified against the manifest's pin."""
    check_unsealed("the reference returns")
    path = verify_references(root)
    try:
        return read_json(path)
    except ValueError as e:
        raise DatasetError(f"{path}: not valid JSON ({e})") from None


def reference_digest(task_references: dict[str, Any]) -> str:
    """sha256 of one task's reference returns (canonical JSON): what a run records it was scored
    with, so that a run scored under another data root's references is named as such."""
    return sha256_json(task_references, separators=(",", ":"))


def shipped_hashes() -> dict[str, str]:
    """File key -> sha256 of the datasets shipped in the package (what results are judged by)."""
    return installed_hashes(SHIPPED_ROOT)


def shipped_references() -> dict[str, Any]:
    """The package's own reference returns, verified against the package's manifest."""
    return load_references(SHIPPED_ROOT)


def shipped_references_sha256() -> str:
    """The sha256 the package's manifest pins for its references.json."""
    verify_references(SHIPPED_ROOT)
    return load_manifest(SHIPPED_ROOT)["references"]["sha256"]


def verify_file(domain: str, task: str, root: Path | None = None, manifest: dict[str, Any] | None = None) -> Path:
    """Check one file against the manifest; return its path or raise :class:`DatasetError`."""
    root = root or data_root()
    manifest = manifest or load_manifest(root)
    key = file_key(domain, task)
    path = root / key
    entry = manifest["files"].get(key)
    if entry is None:
        raise DatasetError(f"{path}: not in the manifest {root / MANIFEST}")
    if not path.exists():
        raise DatasetError(f"{path}: missing (regenerate with `xdio-bench data build {domain}`)")
    size = path.stat().st_size
    if size != entry["bytes"]:
        raise DatasetError(f"{path}: size {size} B, manifest says {entry['bytes']} B")
    digest = sha256_file(path)
    if digest != entry["sha256"]:
        raise DatasetError(
            f"{path}: sha256 {digest[:12]}… does not match the manifest's "
            f"{entry['sha256'][:12]}… (corrupted or modified)"
        )
    return path


@dataclass(frozen=True)
class Trajectories:
    """The demonstrations of one (domain, task): per-trajectory state arrays, actions kept apart."""

    domain: str
    task: str
    states: list[np.ndarray]  # each (T_i + 1, state_dim), float32
    actions: list[np.ndarray]  # each (T_i, action_dim), float32: never handed to a method
    sha256: str

    @property
    def lengths(self) -> np.ndarray:
        return np.array([len(a) for a in self.actions])

    def __len__(self) -> int:
        return len(self.states)


def load_trajectories(domain: str, task: str, root: Path | None = None) -> Trajectories:
    """Load and verify the fixed demonstrations of ``task`` in ``domain``."""
    check_unsealed(f"the dataset {file_key(domain, task)}")
    root = root or data_root()
    manifest = load_manifest(root)
    path = verify_file(domain, task, root, manifest)
    try:
        with np.load(path, allow_pickle=False) as npz:
            states, actions, lengths = npz["states"], npz["actions"], npz["lengths"]
    except (ValueError, KeyError, OSError, zipfile.BadZipFile) as e:
        raise DatasetError(f"{path}: unreadable ({e})") from None
    ends = np.cumsum(lengths)
    state_starts = np.concatenate([[0], ends + np.arange(1, len(lengths) + 1)])[:-1]
    action_starts = ends - lengths
    return Trajectories(
        domain,
        task,
        [states[s : s + n + 1] for s, n in zip(state_starts, lengths)],
        [actions[s : s + n] for s, n in zip(action_starts, lengths)],
        manifest["files"][file_key(domain, task)]["sha256"],
    )


def verify_all(root: Path | None = None) -> list[tuple[str, str | None]]:
    """Check every file the manifest lists, and the reference returns against their pin; return
    ``(key, error or None)`` per file."""
    root = root or data_root()
    manifest = load_manifest(root)
    report: list[tuple[str, str | None]] = []
    for key in sorted(manifest["files"]):
        domain, task = key[: -len(".npz")].split("/")
        try:
            verify_file(domain, task, root, manifest)
            report.append((key, None))
        except DatasetError as e:
            report.append((key, str(e)))
    try:
        verify_references(root, manifest)
        report.append((REFERENCES, None))
    except DatasetError as e:
        report.append((REFERENCES, str(e)))
    return report


def required_files(domain: str | None = None) -> list[tuple[str, str]]:
    """Every (domain, domain task) some cross-domain task uses, in both roles and all splits."""
    from xdio_bench.tasks import TASKS

    needed: set[tuple[str, str]] = set()
    for task in TASKS.values():
        for role in (task.expert, task.agent):
            needed.update((role, t) for t in task.splits.values())
    return sorted(p for p in needed if domain is None or p[0] == domain)


def available_tasks(root: Path | None = None) -> list:
    """The board's cross-domain tasks whose datasets and references are present (``eval``'s
    default; a dial's own levels run when named)."""
    from xdio_bench.tasks import board_tasks

    manifest, references = load_manifest(root), load_references(root)["tasks"]
    present = []
    for t in board_tasks():
        files = {file_key(d, s) for d, s in required_files() if d in (t.expert, t.agent) and s in t.splits.values()}
        if files <= set(manifest["files"]) and t.env_id in references:
            present.append(t)
    if not present:
        raise DatasetError("no task has its datasets; run `xdio-bench data build DOMAIN`")
    return present
