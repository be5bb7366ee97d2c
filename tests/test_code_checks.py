"""The linter, the formatter and the type checker, as `python -m pytest` (and so `.ci/run`) runs
them: ruff's rules and format (pyproject.toml's [tool.ruff]) and mypy over the package and the
reference methods (its [tool.mypy]) against the recorded errors in mypy-baseline.txt, which may
only shrink: a new error fails, and so does a fixed one left in the file (`python -m mypy |
python -m mypy_baseline sync` takes it out)."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _run(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", *args], cwd=ROOT, capture_output=True, text=True, input=stdin)


def test_ruff_lint_finds_nothing():
    out = _run("ruff", "check", "--no-cache", "--output-format", "concise", ".")
    assert out.returncode == 0, out.stdout + out.stderr


def test_every_file_is_as_ruff_formats_it():
    out = _run("ruff", "format", "--no-cache", "--check", ".")
    assert out.returncode == 0, out.stdout + out.stderr


def test_mypy_reports_no_error_outside_its_baseline():
    checked = _run("mypy")
    assert "error:" in checked.stdout or checked.returncode == 0, checked.stdout + checked.stderr  # mypy ran
    out = _run("mypy_baseline", "filter", "--no-colors", "--hide-stats", stdin=checked.stdout)
    assert out.returncode == 0, out.stdout + out.stderr
