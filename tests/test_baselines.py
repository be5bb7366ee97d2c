"""The reference methods in baselines/: they fit a small problem quickly, return maps of the right
shape, are deterministic, and each xDIO ablation switch really removes its loss term."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

from xdio_baselines.cca import CCA
from xdio_baselines.cyclegan import CycleGAN, CycleGANConfig
from xdio_baselines.gw import GW, GWConfig
from xdio_baselines.invariant_features import IFConfig, InvariantFeatures
from xdio_baselines.tcc import TCC, TCCConfig
from xdio_baselines.xdio import XDIO, XDIOConfig, XDIOTrainer
from xdio_bench import entries
from xdio_bench.evaluation.problem import build_problem
from xdio_bench.evaluation.protocol import apply_map
from xdio_bench.methods import AlignmentProblem, CorrespondenceMethod, resolve_method

TINY_XDIO = dict(steps=3, batch_size=8, position_pretrain_steps=3, position_batch_size=16)


def small_problem(task: str, n: int = 6) -> AlignmentProblem:
    """The task's problem with only ``n`` trajectories per split (fast to fit)."""
    problem, _ = build_problem(task, seed=0)

    def cut(d):
        return {k: v[:n] for k, v in d.items()}

    return dataclasses.replace(
        problem,
        expert_proxy=cut(problem.expert_proxy),
        agent_proxy=cut(problem.agent_proxy),
        expert_inference=cut(problem.expert_inference),
    )


@pytest.fixture(scope="module", params=["V-R2R", "M-R2R"])
def problem(request) -> AlignmentProblem:
    return small_problem(request.param)


def tiny(name: str) -> CorrespondenceMethod:
    return {
        "xdio": lambda: XDIO(XDIOConfig(**TINY_XDIO)),
        "cyclegan": lambda: CycleGAN(CycleGANConfig(**TINY_XDIO)),
        "cca": lambda: CCA(),
        "if": lambda: InvariantFeatures(IFConfig(rounds=2, steps_per_round=3, batch_size=16)),
        "gw": lambda: GW(GWConfig(pairs_per_task=1, max_states=20, max_iter=5, sinkhorn_iterations=200, steps=5)),
        "tcc": lambda: TCC(TCCConfig(steps=3, frames=8, map_steps=5)),
    }[name]()


METHODS = list(entries.names("paper", "later"))


@pytest.mark.parametrize("name", METHODS)
def test_reference_names_resolve_with_paper_defaults(name):
    """The registry's name gives its method with the config class's defaults (the paper's, as
    docs/baselines.md states them), not a tuned or tiny one."""
    method = resolve_method(name)
    assert method.name == name
    assert isinstance(method, CorrespondenceMethod)
    assert type(method.config) is method.config_class and method.config == method.config_class()


@pytest.mark.parametrize("name", METHODS)
def test_fit_returns_map_of_right_shape(name, problem):
    state_map = tiny(name).fit(problem, seed=0)
    demos = problem.expert_inference[next(iter(problem.expert_inference))]
    mapped = apply_map(state_map, problem, demos, name)  # checks shape and finiteness
    assert [len(m) for m in mapped] == [len(d) for d in demos]
    assert mapped[0].shape[1] == problem.agent_structure.dim
    x = np.concatenate(demos)[:, problem.expert_structure.body]
    assert state_map(x).shape == (len(x), problem.agent_structure.body_dim)


@pytest.mark.parametrize("name", METHODS)
def test_same_seed_same_map(name, problem):
    x = np.concatenate(problem.expert_proxy[problem.proxy_splits[0]])[:, problem.expert_structure.body]
    first = tiny(name).fit(problem, seed=3)(x)
    second = tiny(name).fit(problem, seed=3)(x)
    np.testing.assert_array_equal(first, second)
    if name != "cca":  # CCA's random trajectory matching barely moves the linear fit
        assert not np.array_equal(first, tiny(name).fit(problem, seed=4)(x))


@pytest.mark.parametrize("name", ["xdio", "cyclegan", "if"])
def test_the_faster_step_loops_map_as_the_old_ones_did_bit_for_bit(name, problem, monkeypatch):
    """The step loops run Adam with foreach=True (fewer Python calls) and xDIO differentiates
    each loss only for the networks it updates; every shipped result was computed with the
    default per-tensor Adam and loss.backward(). On the CPU both give the same weights."""
    import xdio_baselines.xdio as xdio_module

    x = np.concatenate(problem.expert_proxy[problem.proxy_splits[0]])[:, problem.expert_structure.body]
    config = {
        "xdio": lambda: XDIO(XDIOConfig(**{**TINY_XDIO, "steps": 40})),
        "cyclegan": lambda: CycleGAN(CycleGANConfig(**{**TINY_XDIO, "steps": 40})),
        "if": lambda: InvariantFeatures(IFConfig(rounds=2, steps_per_round=40, batch_size=16)),
    }[name]
    fast = config().fit(problem, seed=3)(x)
    adam = torch.optim.Adam
    monkeypatch.setattr(torch.optim, "Adam", lambda *a, foreach=None, **k: adam(*a, foreach=False, **k))
    monkeypatch.setattr(xdio_module, "ONLY_UPDATED_GRADIENTS", False)
    np.testing.assert_array_equal(fast, config().fit(problem, seed=3)(x))


ALL_TERMS = {"adversarial", "cycle", "latent", "mi", "position"}
ADAPTATION_TERMS = {"inference_cycle", "inference_position"}


@pytest.mark.parametrize(
    "switch, removed",
    [
        (None, set()),
        ("mutual_information", {"mi"}),
        ("temporal_preservation", {"position"}),
        ("inference_adaptation", ADAPTATION_TERMS),
    ],
)
def test_ablation_switch_removes_its_loss_term(switch, removed):
    problem = small_problem("V-R2R", n=4)
    kwargs = dict(TINY_XDIO, **({switch: False} if switch else {}))
    trainer = XDIOTrainer(problem, XDIOConfig(**kwargs), seed=0)
    terms = set(trainer.generator_losses(trainer.proxy_batch()))
    if trainer.config.inference_adaptation:
        terms |= set(trainer.adaptation_losses(trainer.inference_batch()))
    assert terms == (ALL_TERMS | ADAPTATION_TERMS) - removed
    assert set(trainer.step()) == terms  # the training step optimises exactly these terms


def test_objective_is_the_weighted_sum_of_the_active_terms():
    """What ψ, φ are stepped on is λ-weighted sum of exactly the returned terms, and a switched-off
    part builds no networks (the ablation trains nothing of it)."""
    problem = small_problem("V-R2R", n=4)
    cfg = XDIOConfig(**TINY_XDIO)
    trainer = XDIOTrainer(problem, cfg, seed=0)
    losses = trainer.generator_losses(trainer.proxy_batch())
    expected = (
        losses["adversarial"]
        + cfg.lambda_cycle * losses["cycle"]
        + cfg.lambda_latent * losses["latent"]
        + cfg.lambda_mi * losses["mi"]
        + cfg.lambda_position * losses["position"]
    )
    assert torch.allclose(trainer.weighted(losses), expected)
    ablated = XDIOTrainer(
        problem,
        XDIOConfig(**TINY_XDIO, mutual_information=False, temporal_preservation=False, inference_adaptation=False),
        seed=0,
    )
    for attribute in ("classifier", "pos_e", "pos_a", "pos_inference", "latent_pos"):
        assert not hasattr(ablated, attribute)


def test_cyclegan_is_xdio_without_its_additions():
    """CycleGAN differs from xDIO in the three switches of the paper's additions, nothing else."""
    cyclegan, paper = dataclasses.asdict(CycleGANConfig()), dataclasses.asdict(XDIOConfig())
    assert cyclegan.keys() == paper.keys()
    assert {k for k in paper if cyclegan[k] != paper[k]} == {
        "mutual_information",
        "temporal_preservation",
        "inference_adaptation",
    }
    assert not (cyclegan["mutual_information"] or cyclegan["temporal_preservation"] or cyclegan["inference_adaptation"])


def test_paper_defaults():
    config = XDIOConfig()
    assert config.lambda_cycle == 2.0
    assert config.lambda_latent == config.lambda_mi == config.lambda_position == config.lambda_adaptation == 1.0
    assert config.mutual_information and config.temporal_preservation and config.inference_adaptation


def test_xdio_training_step(benchmark):
    """One iteration of Algorithm 1 at the paper's reacher sizes and the default batch."""
    problem = small_problem("V-R2R", n=20)
    trainer = XDIOTrainer(problem, XDIOConfig(position_pretrain_steps=3), seed=0)
    benchmark(trainer.step)


def _fingertip_error(state_map, problem: AlignmentProblem, task: str) -> float:
    """The map's ground-truth error (m) on the task's inference demos: fingertip to fingertip."""
    from xdio_bench.evaluation.protocol import map_error
    from xdio_bench.tasks import get_task

    domains = get_task(task)
    envs = (domains.domain("expert").make(), domains.domain("agent").make())
    demos = [d for ds in problem.expert_inference.values() for d in ds]
    return map_error(*envs, np.concatenate(demos), np.concatenate(apply_map(state_map, problem, demos, "test")))


# Per learning method, a budget of seconds and how many times closer to the truth than a random
# linear map its map must come on M-R2R. Measured at seed 0 (cm, fingertip to fingertip; the
# random map 28.9): cca 1.7, if 3.3, xdio 4.4, cyclegan 4.3, gw 2.4, tcc 10.4 (gw and tcc at
# their full budgets 2.6 and 7.1).
LEARNING_BUDGETS = {
    "xdio": (lambda: XDIO(XDIOConfig(steps=200, position_pretrain_steps=100)), 5.0),
    "cca": (lambda: CCA(), 5.0),
    "if": (lambda: InvariantFeatures(IFConfig(rounds=2, steps_per_round=300)), 5.0),
    "cyclegan": (lambda: CycleGAN(CycleGANConfig(steps=200)), 5.0),
    "gw": (lambda: GW(GWConfig(pairs_per_task=2, max_states=40, steps=800, sinkhorn_iterations=1000)), 5.0),
    "tcc": (lambda: TCC(TCCConfig(steps=400, map_steps=800)), 2.5),
}


def test_every_learning_entry_has_a_learning_test():
    assert set(LEARNING_BUDGETS) == set(entries.names("paper", "later")) == set(METHODS)


@pytest.mark.parametrize("name", list(LEARNING_BUDGETS))
def test_each_method_learns_the_correspondence(name):
    """On M-R2R (3-link expert, 2-link agent: a known map, fingertip to fingertip), a budget of
    seconds puts each method's map several times closer to the truth than a random linear map
    with the same proxy moments (LEARNING_BUDGETS)."""
    from xdio_bench.references import RandomLinear

    make, times_closer = LEARNING_BUDGETS[name]
    problem, _ = build_problem("M-R2R", seed=0)
    chance = _fingertip_error(RandomLinear().fit(problem, seed=0), problem, "M-R2R")
    learned = _fingertip_error(make().fit(problem, seed=0), problem, "M-R2R")
    assert learned < chance / times_closer, (learned, chance)


def test_ablation_entries_switch_off_exactly_their_part():
    from xdio_bench.methods import resolve_method

    expected = {
        "xdio": (True, True, True),
        "xdio-no-adaptation": (False, True, True),
        "xdio-no-mi": (True, False, True),
        "xdio-no-temporal": (True, True, False),
        "cyclegan": (False, False, False),
    }
    for name, switches in expected.items():
        c = resolve_method(name).config
        assert (c.inference_adaptation, c.mutual_information, c.temporal_preservation) == switches
        assert resolve_method(name).name == name
