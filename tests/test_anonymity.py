"""The anonymous protocol (docs/specification.md §5): what a method is handed, and that its map
comes back to the documented layout exactly."""

from __future__ import annotations

import numpy as np
import pytest

from xdio_bench.evaluation.anonymity import anonymise, handed_problem
from xdio_bench.evaluation.bco import BCOConfig
from xdio_bench.evaluation.problem import build_problem
from xdio_bench.evaluation.protocol import fit_map, run
from xdio_bench.methods import resolve_method
from xdio_bench.sealing import SealedError
from xdio_bench.tasks import get_task

TINY = BCOConfig(exploration_steps=1_000, inverse_steps=50, policy_steps=50, eval_episodes=2)


@pytest.fixture(scope="module")
def named():
    return build_problem("VC-R2R", seed=0, num_demos=2)[0]


def test_the_anonymous_problem_carries_no_name_no_task_id_and_no_fixed_order(named):
    documented = set(named.expert_structure.names) | set(named.agent_structure.names)
    orders = []
    for seed in (0, 1):
        anonymous, relabelling = anonymise(named, seed)
        assert anonymous.task is None and anonymous.protocol == "anonymous"
        for structure in (anonymous.expert_structure, anonymous.agent_structure):
            assert not set(structure.names) & documented and structure.invariant == ()
            assert structure.body_dim == structure.dim - 2
        assert list(anonymous.expert_inference) == [f"inference-{i}" for i in range(4)]
        assert anonymous.family == named.family and anonymous.num_demos == named.num_demos
        # the columns are the documented ones, permuted; the goal passes through in place
        e = named.expert_structure
        for a, b in zip(anonymous.expert_proxy["proxy-0"], named.expert_proxy["proxy-0"]):
            assert np.array_equal(a[:, : e.body_dim], b[:, e.body][:, relabelling.expert_order])
            assert np.array_equal(a[:, e.body_dim :], b[:, e.goal]) and a.dtype == b.dtype
        orders.append((tuple(relabelling.expert_order), tuple(relabelling.agent_order)))
    assert orders[0] != orders[1], "two seeds, two orders"
    assert anonymise(named, 0)[1].expert_order.tolist() == list(orders[0][0]), "seeded"


def test_a_map_on_the_anonymous_columns_comes_back_exactly(named):
    anonymous, relabelling = anonymise(named, 3)
    truth = resolve_method("ground-truth").fit(named, seed=0)  # documented -> documented
    e_order, a_order = relabelling.expert_order, relabelling.agent_order

    def anonymous_truth(x):  # what a method that learnt the map perfectly would return
        return truth(x[:, np.argsort(e_order)])[:, a_order]

    states = np.concatenate(named.expert_inference["inference-0"]).astype(np.float64)[:, named.expert_structure.body]
    assert np.array_equal(relabelling.restore(anonymous_truth)(states), truth(states))


def test_privileged_entries_are_handed_the_named_problem(named):
    assert handed_problem(named, "anonymous", 0, privileged=True)[0] is named
    assert handed_problem(named, "named", 0, privileged=False)[0] is named


def test_maps_that_read_names_do_not_apply_in_the_anonymous_protocol():
    for method in ("shared-parts", "keypoint-geometry", "joint-reading", "proxy-replay"):
        result = run(resolve_method(method), "M-R2R", 0, config=TINY, protocol="anonymous")
        assert result.status == "not-applicable" and "named protocol only" in result.error, method
        assert result.protocol == "anonymous" and result.protocol_version == 2


class ReachesForHiddenData:
    name = "peeker"

    def __init__(self, reach):
        self.reach = reach

    def fit(self, problem, *, seed):
        self.reach(problem)
        return lambda s: s[:, : problem.agent_structure.body_dim]


@pytest.mark.parametrize(
    "reach, what",
    [
        (
            lambda p: __import__("xdio_bench.data.store", fromlist=["x"]).load_trajectories("Reacher2", "corner-NE"),
            "the dataset Reacher2/corner-NE.npz",
        ),
        (lambda p: __import__("xdio_bench.data.store", fromlist=["x"]).load_references(), "the reference returns"),
        (lambda p: get_task("V-R2R"), "the task table"),
    ],
)
def test_a_method_that_reaches_for_the_benchmarks_data_fails_in_one_line(reach, what):
    result = run(ReachesForHiddenData(reach), "V-R2R", 0, config=TINY, protocol="anonymous")
    assert result.status == "failed" and what in result.error and "\n" not in result.error
    problem, _ = build_problem("V-R2R", seed=0, num_demos=1)
    with pytest.raises(SealedError):
        fit_map(ReachesForHiddenData(reach), problem, 0, "anonymous")


def test_the_named_protocol_still_hands_the_task_table():
    problem, _ = build_problem("V-R2R", seed=0, num_demos=1)
    state_map = fit_map(ReachesForHiddenData(lambda p: get_task(p.task)), problem, 0, "named")
    assert state_map(np.zeros((3, 4))).shape == (3, 4)


def test_xdio_bench_problem_prints_what_each_protocol_hands_a_method():
    from typer.testing import CliRunner

    from xdio_bench.cli import app

    runner = CliRunner()
    args = ["problem", "VC-R2R", "--seed", "0", "--num-demos", "2"]
    anonymous = runner.invoke(app, args, env={"COLUMNS": "300"})
    named = runner.invoke(app, [*args, "--protocol", "named"], env={"COLUMNS": "300"})
    assert anonymous.exit_code == 0 and named.exit_code == 0
    assert "task              None" in anonymous.output and "xDIO/VC-R2R-v0" not in anonymous.output
    assert "body-0 … body-7 | goal goal-0 goal-1" in anonymous.output
    assert "u_elbow" not in anonymous.output and "theta1" not in anonymous.output
    order = anonymise(build_problem("VC-R2R", seed=0, num_demos=2)[0], 0)[1].expert_order.tolist()
    assert f"expert order {order}" in anonymous.output
    assert "task              xDIO/VC-R2R-v0" in named.output and "u_elbow v_elbow" in named.output
    assert "kept from the method" not in named.output
    for bad_args, culprit in (
        (["VC-R2R", "--protocol", "peeking"], "--protocol must be one of"),
        (["VC-R2R", "--seed", "-1"], "--seed"),
        (["VC-R2R", "--num-demos", "0"], "--num-demos must be in 1..200"),
        (["VC-R9R"], "VC-R9R"),
    ):
        bad = runner.invoke(app, ["problem", *bad_args], env={"COLUMNS": "300"})
        assert bad.exit_code == 2 and culprit in bad.output and "Traceback" not in bad.output, bad.output
        assert len(bad.output.strip().splitlines()) == 1, bad.output
