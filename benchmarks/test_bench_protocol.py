"""pytest-benchmark figures for the imitation step, at the protocol's real step budgets (slow):

python -m pytest benchmarks/test_bench_protocol.py --benchmark-enable -m ""
"""

from __future__ import annotations

import numpy as np
import pytest

from xdio_bench.evaluation.bco import (
    BCOConfig,
    Transitions,
    behavioural_cloning,
    evaluate_policy,
    explore,
    fit_inverse_model,
)
from xdio_bench.evaluation.problem import build_problem
from xdio_bench.tasks import get_task

CONFIG = BCOConfig()
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def setting():
    task = get_task("V-R2R")
    env = task.make(domain="agent", task="inference-0")
    body = env.unwrapped.state_structure.body
    data = Transitions.from_episodes(explore(env, 5_000, seed=0), body)
    inverse = fit_inverse_model(data, env, BCOConfig(inverse_steps=200), np.random.default_rng(0))
    _, hidden = build_problem(task, seed=0)
    return env, body, data, inverse, hidden.agent_inference["inference-0"]


def test_bench_inverse_model_fit(benchmark, setting):
    env, body, data, _, _ = setting
    benchmark.pedantic(fit_inverse_model, args=(data, env, CONFIG, np.random.default_rng(0)), rounds=1, iterations=1)


def test_bench_behavioural_cloning(benchmark, setting):
    env, body, _, inverse, demos = setting
    benchmark.pedantic(
        behavioural_cloning, args=(demos, inverse, body, CONFIG, np.random.default_rng(0)), rounds=1, iterations=1
    )


def test_bench_evaluation_episodes(benchmark, setting):
    env, body, _, inverse, demos = setting
    policy = behavioural_cloning(demos, inverse, body, BCOConfig(policy_steps=200), np.random.default_rng(0))
    episodes = benchmark.pedantic(evaluate_policy, args=(env, policy, CONFIG.eval_episodes, 0), rounds=1, iterations=1)
    assert len(episodes) == CONFIG.eval_episodes
