"""Results files (issue 14, defect 7): strict JSON, out-of-range maps, two writers, resuming with
list settings, --no-resume, and default paths that stay inside results/."""

from __future__ import annotations

import json
import textwrap

import numpy as np
import pytest
from typer.testing import CliRunner

from xdio_bench.cli import app
from xdio_bench.evaluation import results as results_io
from xdio_bench.evaluation.bco import BCOConfig
from xdio_bench.evaluation.protocol import RunResult, run

TINY = BCOConfig(exploration_steps=1_000, inverse_steps=50, policy_steps=50, eval_episodes=2)
TINY_YAML = "exploration_steps: 1000\ninverse_steps: 50\npolicy_steps: 50\neval_episodes: 2\n"
runner = CliRunner()


class _Huge:
    name = "huge"

    def fit(self, problem, *, seed):
        return lambda s: np.full_like(s, 1e300)


def test_a_finite_but_huge_map_fails_the_run_and_the_file_is_strict_json(tmp_path):
    result = run(_Huge(), "D-R2R", 0, config=TINY)
    assert result.status == "failed" and "\n" not in result.error
    assert "huge on xDIO/D-R2R-v0: the map returned values beyond float32 range" in result.error
    results = results_io.new_results("huge", "x:Huge", {"settings": {}, "bco": {}})
    out = tmp_path / "r.json"
    results_io.add_run(results, result, out)
    text = out.read_text()
    assert "NaN" not in text and "Infinity" not in text
    json.loads(text, parse_constant=lambda token: pytest.fail(f"non-standard token {token}"))


def test_results_files_are_written_as_strict_json(tmp_path):
    results = results_io.new_results("m", "m", {"settings": {}, "bco": {}})
    bad = RunResult("m", "xDIO/D-R2R-v0", 0, status="failed", error="x", map_error=float("nan"))
    with pytest.raises(ValueError):
        results_io.add_run(results, bad, tmp_path / "r.json")
    assert not (tmp_path / "r.json").exists()


def test_two_writers_of_one_file_lose_no_run(tmp_path):
    """Two processes that loaded the same (empty) file each add their run: both stay."""
    out = tmp_path / "shared.json"
    settings = {"settings": {"num_demos": None}, "bco": {}}
    a = results_io.new_results("m", "m", json.loads(json.dumps(settings)))
    b = results_io.new_results("m", "m", json.loads(json.dumps(settings)))
    results_io.add_run(a, RunResult("m", "xDIO/D-R2R-v0", 0, status="failed", error="x"), out)
    results_io.add_run(b, RunResult("m", "xDIO/D-R2R-v0", 1, status="failed", error="y"), out)
    results_io.add_run(a, RunResult("m", "xDIO/V-R2R-v0", 0, status="failed", error="z"), out)
    runs = json.loads(out.read_text())["runs"]
    assert sorted((r["task"], r["seed"]) for r in runs) == [
        ("xDIO/D-R2R-v0", 0),
        ("xDIO/D-R2R-v0", 1),
        ("xDIO/V-R2R-v0", 0),
    ]
    other = results_io.new_results("other", "other", settings)
    with pytest.raises(results_io.ResultsError, match="another configuration"):
        results_io.add_run(other, RunResult("other", "xDIO/D-R2R-v0", 2, status="failed", error="w"), out)


def test_resume_works_with_list_values_in_the_config(tmp_path):
    (tmp_path / "tiny.yaml").write_text(TINY_YAML + "inverse_hidden: [100, 100]\n")
    out = tmp_path / "r.json"
    args = [
        "eval",
        "identity",
        "--task",
        "D-R2R",
        "--seeds",
        "1",
        "--config",
        str(tmp_path / "tiny.yaml"),
        "--out",
        str(out),
    ]
    assert runner.invoke(app, args).exit_code == 0
    first = json.loads(out.read_text())["runs"]
    again = runner.invoke(app, args, env={"COLUMNS": "300"})
    assert again.exit_code == 0, again.output
    assert json.loads(out.read_text())["runs"] == first  # resumed: nothing rerun, nothing refused


def test_no_resume_keeps_the_runs_of_other_tasks_and_says_so(tmp_path):
    (tmp_path / "tiny.yaml").write_text(TINY_YAML)
    out = tmp_path / "r.json"
    base = ["eval", "identity", "--seeds", "1", "--config", str(tmp_path / "tiny.yaml"), "--out", str(out)]
    assert runner.invoke(app, base + ["--task", "D-R2R"]).exit_code == 0
    result = runner.invoke(app, base + ["--task", "V-R2R", "--no-resume"], env={"COLUMNS": "300"})
    assert result.exit_code == 0, result.output
    assert "--no-resume: rerunning 0 finished run(s)" in result.output and "keeping its 1 run(s)" in result.output
    assert sorted(r["task"] for r in json.loads(out.read_text())["runs"]) == ["xDIO/D-R2R-v0", "xDIO/V-R2R-v0"]


@pytest.mark.parametrize(
    "name,slug",
    [
        ("pkg.mod:Cls", "pkg.mod-cls"),
        ("a/../../b", "a-.-.-b"),
        ("../../etc/passwd", "etc-passwd"),
        ("Mine", "mine"),
        ("///", "method"),
    ],
)
def test_safe_name_never_makes_a_path(name, slug):
    assert results_io.safe_name(name) == slug and "/" not in slug and ".." not in slug


def test_a_name_that_would_leave_results_is_refused_and_nothing_is_written(tmp_path, monkeypatch):
    """A method's name must be a slug: a path-like one is refused in one line before anything
    runs (safe_name, above, would still keep the default --out inside results/)."""
    (tmp_path / "slashy_methods.py").write_text(
        textwrap.dedent("""
        class Slashy:
            name = "../../escaped/method"
            def fit(self, problem, *, seed):
                return lambda s: s
    """)
    )
    (tmp_path / "tiny.yaml").write_text(TINY_YAML)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(
        app,
        ["eval", "slashy_methods:Slashy", "--task", "D-R2R", "--seeds", "1", "--config", "tiny.yaml"],
        env={"COLUMNS": "300"},
    )
    assert result.exit_code == 2 and "its name '../../escaped/method' is not a slug" in result.output
    assert len(result.output.strip().splitlines()) == 1 and "Traceback" not in result.output
    assert not (tmp_path / "results").exists() and not list(tmp_path.rglob("*.json"))


@pytest.mark.slow  # two real processes, ~15-30 s on the shared 2-core machine
def test_two_processes_sharing_one_out_lose_no_run(tmp_path):
    """Two `eval` processes started together on one --out (different seeds): both load the file
    before either has written, so without the lock and merge the last writer drops the other's run."""
    import subprocess
    import sys

    (tmp_path / "tiny.yaml").write_text(TINY_YAML)
    out = tmp_path / "shared.json"
    procs = [
        subprocess.Popen(
            [
                sys.executable,
                "-m",
                "xdio_bench.cli",
                "eval",
                "identity",
                "--task",
                "D-R2R",
                "--seeds",
                "1",
                "--seed-start",
                str(seed),
                "--config",
                str(tmp_path / "tiny.yaml"),
                "--out",
                str(out),
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        for seed in (0, 1)
    ]
    for p in procs:
        assert p.wait(timeout=300) == 0, p.stderr.read().decode()[-2000:]
    assert sorted(r["seed"] for r in json.loads(out.read_text())["runs"]) == [0, 1]
