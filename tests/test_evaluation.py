"""The evaluation protocol (docs/specification.md §5–§6): interface, problem, scorer, failures, reproducibility."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from typer.testing import CliRunner

from xdio_bench.cli import app
from xdio_bench.data.store import load_references
from xdio_bench.evaluation.bco import BCOConfig
from xdio_bench.evaluation.problem import build_problem
from xdio_bench.evaluation.protocol import run
from xdio_bench.evaluation.scoring import ReferenceGapError, normalised_score
from xdio_bench.evaluation.stats import iqm, stratified_bootstrap_ci
from xdio_bench.methods import AlignmentProblem, CorrespondenceMethod, MethodError, resolve_method

TINY = BCOConfig(exploration_steps=1_000, inverse_steps=50, policy_steps=50, eval_episodes=2)
TINY_YAML = "exploration_steps: 1000\ninverse_steps: 50\npolicy_steps: 50\neval_episodes: 2\n"
runner = CliRunner()


def test_problem_exposes_only_what_the_spec_allows():
    problem, hidden = build_problem("V-R2R", seed=0)
    fields = {f.name for f in dataclasses.fields(AlignmentProblem)}
    assert fields == {
        "task",
        "expert_structure",
        "agent_structure",
        "expert_proxy",
        "agent_proxy",
        "expert_inference",
        "num_proxy",
        "num_demos",
        "family",
        "protocol",
    }
    assert set(problem.expert_proxy) == set(problem.agent_proxy) == {f"proxy-{j}" for j in range(4)}
    assert set(problem.expert_inference) == {f"inference-{j}" for j in range(4)}
    for trajectories in problem.expert_proxy.values():
        assert len(trajectories) == 200 and trajectories[0].shape[1] == 6
    # The agent's own inference demos stay with the protocol.
    assert set(hidden.agent_inference) == set(problem.expert_inference)


@pytest.mark.parametrize("m,k", [(1, 1), (2, 5), (4, 200)])
def test_fewer_proxy_tasks_and_demos_are_chosen_reproducibly(m, k):
    a, _ = build_problem("M-R2R", seed=3, num_proxy=m, num_demos=k)
    b, _ = build_problem("M-R2R", seed=3, num_proxy=m, num_demos=k)
    assert len(a.expert_proxy) == m and a.num_demos == k
    assert a.proxy_splits == b.proxy_splits
    for split in a.expert_inference:
        assert len(a.expert_inference[split]) == k
        for x, y in zip(a.expert_inference[split], b.expert_inference[split]):
            np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize("kwargs", [{"num_proxy": 0}, {"num_proxy": 5}, {"num_demos": 0}, {"num_demos": 201}])
def test_out_of_range_m_and_k_are_rejected(kwargs):
    with pytest.raises(ValueError, match="--num-"):
        build_problem("D-R2R", seed=0, **kwargs)


def test_m_a2a_v1_takes_up_to_its_files_400_demos():
    with pytest.raises(ValueError, match=r"--num-demos must be in 1\.\.400 for M-A2A-v1, got 401"):
        build_problem("M-A2A-v1", seed=0, num_demos=401)
    problem, hidden = build_problem("M-A2A-v1", seed=0)
    assert problem.num_demos == 400 and {len(d) for d in hidden.agent_inference.values()} == {400}


def test_scorer_anchors():
    refs = load_references()["tasks"]["xDIO/V-R2R-v0"]["inference-0"]
    r_random, r_expert = refs["random"]["mean_return"], refs["expert"]["mean_return"]
    assert normalised_score(r_expert, r_random, r_expert) == pytest.approx(1.0)
    assert normalised_score(r_random, r_random, r_expert) == pytest.approx(0.0)
    assert normalised_score(2 * r_random, r_random, r_expert) < 0  # not clipped
    with pytest.raises(ReferenceGapError):
        normalised_score(1.0, -3.0, -3.0)


def test_iqm_and_bootstrap_interval():
    values = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 100.0])
    assert iqm(values) == pytest.approx(np.mean([2.0, 3.0, 4.0, 5.0]))
    scores = np.random.default_rng(0).normal(0.8, 0.05, (10, 4))
    lo, hi = stratified_bootstrap_ci(scores)
    assert lo < iqm(scores) < hi and hi - lo < 0.1


def test_reference_methods_resolve_and_satisfy_the_protocol():
    for name in ("identity", "moment-matching", "shared-parts", "random", "self-demo"):
        assert isinstance(resolve_method(name), CorrespondenceMethod)
    with pytest.raises(MethodError, match="unknown method 'nope'"):
        resolve_method("nope")


def test_moment_matching_recovers_the_viewpoint_shift():
    problem, _ = build_problem("V-R2R", seed=0)
    state_map = resolve_method("moment-matching").fit(problem, seed=0)
    states = np.concatenate(problem.expert_inference["inference-0"])[:, :4].astype(np.float64)
    expected = states.copy()
    expected[:, 0] -= np.pi
    assert np.abs(state_map(states) - expected)[:, 0].mean() < 0.05


def test_shared_parts_copies_the_torso_and_the_four_common_legs_on_m_a2a():
    problem, _ = build_problem("M-A2A", seed=0)
    states = np.concatenate(problem.expert_inference["inference-0"])[:, problem.expert_structure.body]
    mapped = resolve_method("shared-parts").fit(problem, seed=0)(states)
    a, e = problem.agent_structure, problem.expert_structure
    assert mapped.shape == (len(states), a.body_dim)
    for j, name in enumerate(a.names[a.body]):
        assert np.array_equal(mapped[:, j], states[:, e.names.index(name)]), name
    assert "hip_5" not in a.names and "hip_5" in e.names  # Ant6's extra legs are dropped


def test_a_non_finite_return_fails_the_run_with_the_split_named(monkeypatch):
    """A map whose imitation returns NaN (here: evaluation's rewards made NaN) is a failed run,
    not a score: the inference record is checked before it is kept."""
    import xdio_bench.evaluation.protocol as protocol

    real = protocol.evaluate_policy

    def nan_rewards(*args, **kwargs):
        episodes = real(*args, **kwargs)
        return [dataclasses.replace(e, rewards=np.full_like(e.rewards, np.nan)) for e in episodes]

    monkeypatch.setattr(protocol, "evaluate_policy", nan_rewards)
    result = run(resolve_method("identity"), "D-R2R", 0, config=TINY)
    assert result.status == "failed" and result.inference == {} and result.score is None
    assert result.error == (
        "identity on xDIO/D-R2R-v0: the imitation of the mapped demos gave a non-finite return on inference-0"
    )


def test_shared_parts_is_not_applicable_where_no_dimension_names_match():
    result = run(resolve_method("shared-parts"), "M-A2C", 0, config=TINY, protocol="named")
    assert result.status == "not-applicable" and "no dimension named rootx" in result.error


class _Bad:
    def __init__(self, kind):
        self.name, self.kind = f"bad-{kind}", kind

    def fit(self, problem, *, seed):
        if self.kind == "fit-raises":
            raise RuntimeError("boom")

        def state_map(s):
            if self.kind == "shape":
                return s[:, :3]
            if self.kind == "nan":
                return np.full_like(s, np.nan)
            raise ZeroDivisionError("map bug")

        return state_map


@pytest.mark.parametrize(
    "kind,message",
    [
        ("shape", r"returned shape \(\d+, 3\), expected \(\d+, 4\)"),
        ("nan", "NaN"),
        ("raises", "raised ZeroDivisionError"),
        ("fit-raises", "RuntimeError: boom"),
    ],
)
def test_bad_maps_fail_the_run_with_one_line_naming_method_and_task(kind, message):
    result = run(_Bad(kind), "D-R2R", 0, config=TINY)
    assert result.status == "failed"
    assert f"bad-{kind}" in result.error and "xDIO/D-R2R-v0" in result.error
    assert "\n" not in result.error
    assert __import__("re").search(message, result.error)


def test_identity_is_not_applicable_where_bodies_differ():
    result = run(resolve_method("identity"), "M-R2R", 0, config=TINY, protocol="named")
    assert result.status == "not-applicable" and "xDIO/M-R2R-v0 has 6 -> 4" in result.error


@pytest.fixture
def outside_module(tmp_path, monkeypatch):
    """A method in a module outside the package, importable only through sys.path."""
    (tmp_path / "my_outside_methods.py").write_text(
        textwrap.dedent("""
        import numpy as np

        class Shift:
            name = "shift"
            def fit(self, problem, *, seed):
                return lambda s: s - np.array([np.pi, 0, 0, 0])

        class BadShape:
            name = "bad-shape"
            def fit(self, problem, *, seed):
                return lambda s: s[:, :1]
    """)
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    (tmp_path / "tiny.yaml").write_text(TINY_YAML)
    return tmp_path


def test_module_class_method_from_outside_the_package(outside_module):
    out = outside_module / "res.json"
    result = runner.invoke(
        app,
        [
            "eval",
            "my_outside_methods:Shift",
            "--task",
            "V-R2R",
            "--seeds",
            "1",
            "--config",
            str(outside_module / "tiny.yaml"),
            "--out",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    results = json.loads(out.read_text())
    assert results["method"] == "shift" and results["runs"][0]["status"] == "ok"
    assert len(results["runs"][0]["inference"]["inference-0"]["returns"]) == 2
    for key in ("package_version", "git_commit", "references_sha256"):
        assert key in results["provenance"]
    assert any(k.startswith("Reacher2ThirdPerson/") for k in results["dataset_hashes"])


def test_a_failing_run_is_recorded_and_the_others_go_on(outside_module):
    out = outside_module / "bad.json"
    result = runner.invoke(
        app,
        [
            "eval",
            "my_outside_methods:BadShape",
            "--task",
            "V-R2R",
            "--task",
            "D-R2R",
            "--seeds",
            "2",
            "--config",
            str(outside_module / "tiny.yaml"),
            "--out",
            str(out),
        ],
        env={"COLUMNS": "300"},
    )
    assert result.exit_code == 1
    assert "bad-shape on xDIO/V-R2R-v0: the map returned shape" in result.output
    assert "Traceback" not in result.output
    runs = json.loads(out.read_text())["runs"]
    assert len(runs) == 4 and all(r["status"] == "failed" for r in runs)


def test_unknown_method_and_task_are_one_line_errors():
    for args, culprit in (
        (["eval", "nope"], "unknown method 'nope'"),
        (["eval", "identity", "--task", "Q-R2R"], "unknown task 'Q-R2R'"),
    ):
        result = runner.invoke(app, args, env={"COLUMNS": "300"})
        assert result.exit_code == 2 and culprit in result.output and "Traceback" not in result.output


def test_same_seed_same_returns_in_two_processes(tmp_path):
    (tmp_path / "tiny.yaml").write_text(TINY_YAML)
    returns = []
    for i in range(2):
        out = tmp_path / f"r{i}.json"
        subprocess.run(
            [
                sys.executable,
                "-m",
                "xdio_bench.cli",
                "eval",
                "moment-matching",
                "--task",
                "D-R2R",
                "--seeds",
                "1",
                "--config",
                str(tmp_path / "tiny.yaml"),
                "--out",
                str(out),
            ],
            check=True,
            capture_output=True,
        )
        run_ = json.loads(out.read_text())["runs"][0]
        returns.append({s: r["returns"] for s, r in run_["inference"].items()})
    assert returns[0] == returns[1]


def test_resume_skips_finished_runs(tmp_path):
    (tmp_path / "tiny.yaml").write_text(TINY_YAML)
    out = tmp_path / "r.json"
    args = ["eval", "identity", "--task", "D-R2R", "--config", str(tmp_path / "tiny.yaml"), "--out", str(out)]
    assert runner.invoke(app, args + ["--seeds", "1"]).exit_code == 0
    first = json.loads(out.read_text())["runs"][0]
    assert runner.invoke(app, args + ["--seeds", "2"]).exit_code == 0
    runs = json.loads(out.read_text())["runs"]
    assert [r["seed"] for r in runs] == [0, 1] and runs[0] == first


def test_resume_reruns_a_run_whose_dataset_was_rebuilt(tmp_path):
    (tmp_path / "tiny.yaml").write_text(TINY_YAML)
    out = tmp_path / "r.json"
    args = [
        "eval",
        "identity",
        "--task",
        "D-R2R",
        "--config",
        str(tmp_path / "tiny.yaml"),
        "--out",
        str(out),
        "--seeds",
        "1",
    ]
    assert runner.invoke(app, args).exit_code == 0
    results = json.loads(out.read_text())
    key = next(iter(results["runs"][0]["dataset_hashes"]))
    results["runs"][0]["dataset_hashes"][key] = "0" * 64  # as if built from an older version of the file
    results["runs"][0]["score"] = -123.0
    out.write_text(json.dumps(results))
    result = runner.invoke(app, args)
    assert result.exit_code == 0 and "since rebuilt" in result.output
    runs = json.loads(out.read_text())["runs"]
    assert len(runs) == 1 and runs[0]["score"] != -123.0 and runs[0]["dataset_hashes"][key] != "0" * 64


def test_bco_alpha_rounds_run_and_extend_the_inverse_models_data():
    from dataclasses import replace

    from xdio_bench.evaluation.bco import Transitions, bco, explore, fit_inverse_model
    from xdio_bench.tasks import get_task

    config = replace(TINY, alpha_iterations=2, alpha_steps=200)
    env = get_task("D-R2R").make(domain="agent", task="inference-0")
    body = env.unwrapped.state_structure.body
    rng = np.random.default_rng(0)
    inverse = fit_inverse_model(Transitions.from_episodes(explore(env, 500, 0), body), env, config, rng)
    _, hidden = build_problem("D-R2R", seed=0, num_demos=3)
    policy, refined = bco(env, hidden.agent_inference["inference-0"], inverse, body, config, 0, rng)
    assert len(refined.data.states) >= len(inverse.data.states) + 2 * 200
    assert policy(env.reset(seed=0)[0]).shape == (2,)


def test_provenance_dirty_flag_counts_code_not_results(tmp_path):
    """A sweep writes its results into the tracked leaderboard; that alone must not mark the
    commit that produced them as modified, while an edited source file must."""
    from xdio_bench._io import git_commit

    def git(*args):
        subprocess.run(
            ["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=tmp_path, check=True, capture_output=True
        )

    (tmp_path / "pkg").mkdir()
    (tmp_path / "leaderboard" / "results").mkdir(parents=True)
    (tmp_path / "pkg" / "code.py").write_text("x = 1\n")
    (tmp_path / "leaderboard" / "results" / "m.json").write_text("{}\n")
    git("init", "-q")
    git("add", "-A")
    git("commit", "-qm", "init")
    assert not git_commit(tmp_path / "pkg").endswith("-dirty")
    (tmp_path / "leaderboard" / "results" / "m.json").write_text('{"runs": []}\n')
    assert not git_commit(tmp_path / "pkg").endswith("-dirty")
    (tmp_path / "pkg" / "code.py").write_text("x = 2\n")
    assert git_commit(tmp_path / "pkg").endswith("-dirty")
