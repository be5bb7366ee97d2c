"""Step throughput of every xDIO env next to Gymnasium's own env of the same body.

Figures, not assertions: run ``python -m pytest benchmarks --benchmark-enable -m ""`` and
compare the ``mean`` column within a group (target: at most 1.15x the Gymnasium env).
"""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

import xdio_bench  # noqa: F401
from xdio_bench.tasks import DOMAINS

STEPS = 1000
REFERENCE = {"reacher": "Reacher-v5", "Ant4": "Ant-v5", "Ant6": "Ant-v5", "HalfCheetah": "HalfCheetah-v5"}


def _reference_for(domain) -> str:
    return REFERENCE.get(domain.name, REFERENCE.get(domain.family, "Reacher-v5"))


def _stepper(env_id: str):
    env = gymnasium.make(env_id)
    env.reset(seed=0)
    actions = np.random.default_rng(0).uniform(-1, 1, (STEPS, *env.action_space.shape)).astype(np.float32)

    def run():
        for a in actions:
            _, _, terminated, truncated, _ = env.step(a)
            if terminated or truncated:
                env.reset()

    return run


CASES = [(d.env_id, _reference_for(d)) for d in DOMAINS.values()]
CASES += sorted({(ref, ref) for _, ref in CASES})


@pytest.mark.parametrize("env_id,group", CASES, ids=[c[0] for c in CASES])
def test_step_throughput(benchmark, env_id, group):
    benchmark.group = f"{STEPS} steps, vs {group}"
    benchmark(_stepper(env_id))
