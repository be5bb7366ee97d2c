"""What a user configures, checked before any work starts: BCO overrides from a YAML file
(``--config``; each key and value by :func:`xdio_bench.evaluation.bco.check_overrides`) and the
commands' numeric options (``--seed-start``, ``--alpha``, ...). Every problem is one line
naming the file and key, or the option."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from xdio_bench.evaluation.bco import check_overrides, integer_problem


def yaml_problem(error: Exception) -> str:
    """A YAML parse error in one line: PyYAML's own spans several, with a caret drawing."""
    import yaml

    if isinstance(error, yaml.MarkedYAMLError) and error.problem_mark is not None:
        mark = error.problem_mark
        return f"{error.problem} at line {mark.line + 1}, column {mark.column + 1}"
    return " ".join(str(error).split())


def load_overrides(path: Path) -> dict[str, Any]:
    """BCO hyperparameter overrides from YAML (``yaml.safe_load``; an empty file: none), checked
    key by key; lists become tuples (the config's own type). An unreadable file, an unknown
    field or a value of the wrong type or range is a one-line ValueError naming the file."""
    import yaml

    try:
        overrides = yaml.safe_load(Path(path).read_text())
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as e:
        raise ValueError(f"{path}: not a readable YAML file ({yaml_problem(e)})") from None
    return check_overrides({} if overrides is None else overrides, str(path))


def check_option(option: str, value: Any, minimum: int) -> int:
    """``value`` of the integer command-line ``option`` if it is >= ``minimum``, else a
    one-line ValueError naming the option (``--alpha: must be an integer >= 0, got -1``)."""
    problem = integer_problem(value, minimum)
    if problem:
        raise ValueError(f"{option}: {problem}")
    return value
