"""Normalised scores (docs/specification.md §6): 1 is the expert, 0 the random policy; not clipped."""

from __future__ import annotations

import math


class ReferenceGapError(ValueError):
    """The expert's and the random policy's reference returns coincide: no score is defined."""


def normalised_score(episode_return: float, random_return: float, expert_return: float) -> float:
    gap = expert_return - random_return
    if not math.isfinite(gap) or abs(gap) < 1e-12:
        raise ReferenceGapError(
            f"reference gap is {gap!r} (expert {expert_return!r}, random "
            f"{random_return!r}); the task's references are broken"
        )
    return (episode_return - random_return) / gap
