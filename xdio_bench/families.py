"""Per-family defaults, in one table: what differs between the arms and the legged bodies.

Every domain belongs to a family (``Domain.family`` in :mod:`xdio_bench.tasks`); code that
needs a per-family setting looks it up here instead of testing the family's name.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Literal

FamilyName = Literal["reacher", "locomotion"]


@dataclass(frozen=True)
class Family:
    name: FamilyName
    # BCO settings that differ from BCOConfig's defaults (which are the arms' and the paper's);
    # the legged bodies need more exploration, wider networks and longer fits
    bco: Mapping[str, Any]
    # the domain task the agent explores in for its inverse model (fixed: docs/protocol.md)
    exploration_task: str
    # `xdio-bench render`'s default frame rate: the arms 5x slowed (an arm reaches in 20 steps),
    # the legged bodies in real time
    render_fps: int
    planar_goals: bool = field(default=False)  # goals are points on the arm's plane (drawn in path plots)


FAMILIES: Mapping[str, Family] = MappingProxyType(
    {
        "reacher": Family(
            "reacher",
            bco=MappingProxyType({}),
            exploration_task="corner-NE",
            render_fps=10,
            planar_goals=True,
        ),
        "locomotion": Family(
            "locomotion",
            bco=MappingProxyType(
                {
                    "exploration_steps": 200_000,
                    "inverse_hidden": (256, 256),
                    "policy_hidden": (256, 256),
                    "inverse_steps": 20_000,
                    "policy_steps": 20_000,
                    "eval_episodes": 20,
                }
            ),
            exploration_task="arc-45",
            render_fps=20,
        ),
    }
)


def get_family(name: str) -> Family:
    if name not in FAMILIES:
        raise ValueError(f"unknown family {name!r}; valid: {', '.join(FAMILIES)}")
    return FAMILIES[name]
