"""BCO overrides from a YAML file (``--config``), checked against :class:`BCOConfig`'s fields."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from xdio_bench.evaluation.bco import BCOConfig


def load_overrides(path: Path) -> dict[str, Any]:
    """BCO hyperparameter overrides from YAML (``yaml.safe_load``); lists become tuples (the
    config's own type). An unreadable file or an unknown field is a one-line ValueError."""
    import yaml

    try:
        overrides = yaml.safe_load(Path(path).read_text()) or {}
    except (OSError, yaml.YAMLError) as e:
        raise ValueError(f"{path}: not a readable YAML file ({e})") from None
    fields = {f.name for f in dataclasses.fields(BCOConfig)}
    if not isinstance(overrides, dict) or any(k not in fields for k in overrides):
        unknown = [k for k in overrides if k not in fields] if isinstance(overrides, dict) else overrides
        raise ValueError(f"{path}: unknown BCO settings {unknown}; valid: {', '.join(fields)}")
    return {k: tuple(v) if isinstance(v, list) else v for k, v in overrides.items()}
