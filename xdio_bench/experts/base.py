"""What every expert is: an ``act(unwrapped_env, rng)`` on the physics, with demonstration noise."""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np

# Gaussian action noise of the demonstrators (before clipping): small, so that demonstrations of
# one task differ from each other while staying successful.
DEMO_NOISE_STD = 0.1


class Expert(Protocol):
    @property
    def expert_id(self) -> str: ...

    def act(self, env: Any, rng: np.random.Generator | None = None) -> np.ndarray: ...
