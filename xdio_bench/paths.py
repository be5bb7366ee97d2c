"""Where the checkout's own folders are: the leaderboard's entries and the docs.

They live beside the package in the repository (``leaderboard/``, ``docs/``), not inside it, so
a command that reads them finds them from the package's own location, never from the working
directory: run from elsewhere, it reads the same board, or says in one line that there is none.
"""

from __future__ import annotations

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def repo_root() -> Path | None:
    """The checkout the package runs from (a clone or an editable install); None for a wheel."""
    root = PACKAGE_DIR.parent
    return root if (root / "pyproject.toml").is_file() else None


def _repo_folder(name: str, marker: str) -> Path:
    root = repo_root()
    if root is None or not (root / name / marker).exists():
        raise FileNotFoundError(
            f"no {name}/ folder beside the installed xdio_bench package "
            f"({PACKAGE_DIR.parent}); run from a clone or pass the folder explicitly"
        )
    return root / name


def leaderboard_root() -> Path:
    """The repository's ``leaderboard/`` (its ``results/`` and ``cards/``)."""
    return _repo_folder("leaderboard", "results")


def docs_root() -> Path:
    """The repository's ``docs/``."""
    return _repo_folder("docs", "results_intro.md")
