"""Small I/O helpers shared by datasets, weights and results: atomic writes, hashing, JSON."""

from __future__ import annotations

import hashlib
import io
import json
import os
import tempfile
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np


def atomic_write_bytes(path: str | Path, payload: bytes) -> None:
    """Write ``payload`` to ``path`` so that a reader sees the old file or the new one, never half."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(payload)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)  # mkstemp makes 0600; data, weights and results are for everyone to read
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_json(path: str | Path, obj: Any, strict: bool = False) -> None:
    """Write ``obj`` as indented JSON atomically. ``strict``: refuse NaN and inf (standard JSON has
    no token for them; results files must be readable by any JSON parser)."""
    text = json.dumps(obj, indent=2, sort_keys=True, allow_nan=not strict)
    atomic_write_bytes(path, (text + "\n").encode())


def _no_constant(token: str) -> Any:
    raise ValueError(f"non-standard JSON token {token}")


def read_json(path: str | Path, strict: bool = False) -> Any:
    """Parse a JSON file; ``strict`` refuses the non-standard NaN / Infinity tokens."""
    with open(path, encoding="utf-8") as f:
        return json.load(f, parse_constant=_no_constant) if strict else json.load(f)


def sha256_bytes(payload: bytes) -> str:
    return hashlib.sha256(payload).hexdigest()


def sha256_json(obj: Any, separators: tuple[str, str] | None = None) -> str:
    """sha256 of ``obj`` as sorted-key JSON (``separators`` as ``json.dumps`` takes them): a
    digest of a settings or references dict that does not depend on key order."""
    return sha256_bytes(json.dumps(obj, sort_keys=True, separators=separators).encode())


def sha256_file(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def npz_bytes(arrays: Mapping[str, np.ndarray]) -> bytes:
    """A compressed ``.npz`` whose bytes depend only on the arrays.

    ``np.savez_compressed`` stamps each member with the current time, so the same data saved
    twice differs; here every member gets the fixed DOS epoch and the arrays are written in
    sorted order, which makes a regenerated dataset reproduce its sha256.
    """
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name in sorted(arrays):
            member = io.BytesIO()
            np.lib.format.write_array(member, np.ascontiguousarray(arrays[name]), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, member.getvalue(), compresslevel=9)
    return buffer.getvalue()


# Outputs, not inputs: a sweep writing its results into the tracked leaderboard (or a rebuilt
# results document) must not mark the code that produced them as modified.
OUTPUT_PATHS = ("leaderboard", "docs")


def git_commit(cwd: str | Path | None = None) -> str | None:
    """The commit of the working tree the package runs from, or None outside a git checkout;
    ``-dirty`` appended when a tracked file outside ``OUTPUT_PATHS`` differs from it."""
    import subprocess

    here = Path(cwd) if cwd else Path(__file__).resolve().parent
    inputs = [":(top)", *(f":(top,exclude){p}" for p in OUTPUT_PATHS)]
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=10, check=True
        )
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no", "--", *inputs],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")
