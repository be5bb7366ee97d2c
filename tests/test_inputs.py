"""Strict inputs (issue 32): every BCO setting and numeric option is checked before any work
starts (one line naming the file and key, or the option; exit 2; nothing written); a method's
name is a slug; nothing a method's fit or map raises takes the process down, save the user's own
Ctrl-C; and a results file is resumed only by the method spec that wrote it."""

from __future__ import annotations

import dataclasses
import json
import re
import signal
import textwrap
import threading
from pathlib import Path

import pytest
from typer.testing import CliRunner

from xdio_bench.cli import app
from xdio_bench.evaluation.bco import SETTING_RULES, BCOConfig, check_overrides, default_config
from xdio_bench.evaluation.config import load_overrides
from xdio_bench.evaluation.protocol import MethodExit, method_code, run
from xdio_bench.families import FAMILIES
from xdio_bench.methods import MethodError, resolve_method

TINY = BCOConfig(exploration_steps=1_000, inverse_steps=50, policy_steps=50, eval_episodes=2)
TINY_YAML = "exploration_steps: 1000\ninverse_steps: 50\npolicy_steps: 50\neval_episodes: 2\n"
runner = CliRunner()

METHODS = '''
import os, signal, time
import numpy as np

class Exits:
    name = "exits"
    def fit(self, problem, *, seed):
        raise SystemExit(3)

class Interrupts:
    name = "interrupts"
    def fit(self, problem, *, seed):
        raise KeyboardInterrupt

class MapExits:
    name = "map-exits"
    def fit(self, problem, *, seed):
        def state_map(s):
            raise SystemExit("bye")
        return state_map

class Complex:
    name = "complex"
    def fit(self, problem, *, seed):
        d = problem.agent_structure.body_dim
        return lambda s: s[:, :d] + 0.5j

class NumberName:
    name = 42
    def fit(self, problem, *, seed):
        return lambda s: s

class EmptyName:
    name = ""
    def fit(self, problem, *, seed):
        return lambda s: s

class SameA:
    name = "same"
    def fit(self, problem, *, seed):
        return lambda s: s

class SameB:
    name = "same"
    def fit(self, problem, *, seed):
        return lambda s: 2 * s

class CtrlC:
    """The user presses Ctrl-C while it fits (a real SIGINT to the process)."""
    name = "ctrl-c"
    swallow = False
    def fit(self, problem, *, seed):
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(5)  # the signal's handler raises in here
        except KeyboardInterrupt:
            if not self.swallow:
                raise
        return lambda s: s

class CtrlCSwallowed(CtrlC):
    """... and it catches the KeyboardInterrupt and returns a map (as "stop training early" does)."""
    name = "ctrl-c-swallowed"
    swallow = True
'''


@pytest.fixture
def methods(tmp_path, monkeypatch):
    """tmp_path with the module ``strict_input_methods`` (importable) and tiny.yaml, as cwd."""
    (tmp_path / "strict_input_methods.py").write_text(textwrap.dedent(METHODS))
    (tmp_path / "tiny.yaml").write_text(TINY_YAML)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _files(folder: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(folder)): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file() and "__pycache__" not in p.parts
    }


def _one_line(result, culprit: str) -> None:
    assert result.exit_code == 2, result.output
    assert culprit in result.output and "Traceback" not in result.output, result.output
    assert result.output.strip().startswith("error:") and len(result.output.strip().splitlines()) == 1, result.output


# -- BCO settings: one rule per field ------------------------------------------------------------
def test_every_bco_field_has_a_rule_and_every_shipped_config_passes_it():
    assert set(SETTING_RULES) == {f.name for f in dataclasses.fields(BCOConfig)}
    for family in FAMILIES:
        config = default_config(family)
        for name, value in dataclasses.asdict(config).items():
            assert SETTING_RULES[name](value) is None, (family, name, value)
        # as a results file records it (lists), it reads back as the same config
        assert BCOConfig(**check_overrides(json.loads(json.dumps(config.to_dict())))) == config


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("policy_steps", "lots", "policy_steps: must be an integer >= 1, got 'lots'"),
        ("policy_steps", 1.5, "policy_steps: must be an integer >= 1, got 1.5"),
        ("policy_steps", -5, "policy_steps: must be an integer >= 1, got -5"),
        ("policy_steps", 0, "policy_steps: must be an integer >= 1, got 0"),
        ("eval_episodes", True, "eval_episodes: must be an integer >= 1, got True"),
        ("alpha_iterations", -1, "alpha_iterations: must be an integer >= 0, got -1"),
        ("batch_size", 256.0, "batch_size: must be an integer >= 1, got 256.0"),
        ("learning_rate", 0.0, "learning_rate: must be a finite number > 0, got 0.0"),
        ("learning_rate", float("nan"), "learning_rate: must be a finite number > 0, got nan"),
        (
            "learning_rate",
            "1e-3",
            "learning_rate: must be a finite number > 0, got '1e-3' (YAML reads 1e-3 as text; write 0.001 or 1.0e-3)",
        ),
        ("alpha_noise", -0.1, "alpha_noise: must be a finite number >= 0, got -0.1"),
        ("alpha_noise", float("inf"), "alpha_noise: must be a finite number >= 0, got inf"),
        ("inverse_hidden", (64, 0), "inverse_hidden: must be a list of layer widths, each an integer >= 1"),
        ("policy_hidden", 64, "policy_hidden: must be a list of layer widths"),
        ("policy_hidden", [64.0], "policy_hidden: must be a list of layer widths"),
        ("match_pace", 1, "match_pace: must be true or false, got 1"),
    ],
)
def test_a_bad_bco_value_is_refused_wherever_a_config_is_made(field, value, message):
    with pytest.raises(ValueError, match="^f.yaml: " + re.escape(message)):
        check_overrides({field: value}, "f.yaml")
    with pytest.raises(ValueError, match=f"^BCOConfig.{field}: "):
        dataclasses.replace(TINY, **{field: value})


def test_good_values_pass_and_lists_become_tuples():
    checked = check_overrides(
        {"inverse_hidden": [32, 32], "learning_rate": 1, "alpha_noise": 0.0, "match_pace": True, "policy_hidden": []}
    )
    assert checked == {
        "inverse_hidden": (32, 32),
        "learning_rate": 1,
        "alpha_noise": 0.0,
        "match_pace": True,
        "policy_hidden": (),
    }
    assert BCOConfig(inverse_hidden=[8]).inverse_hidden == (8,)  # hashable: the inverse cache's key


def test_a_config_file_is_checked_whole_before_it_is_used(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("")
    assert load_overrides(path) == {}
    path.write_text("- 1\n- 2\n")
    with pytest.raises(ValueError, match=r"c.yaml: BCO overrides are a mapping of setting: value, got list"):
        load_overrides(path)
    path.write_text("policy_steps: [1\n")
    with pytest.raises(ValueError) as e:
        load_overrides(path)
    assert "\n" not in str(e.value) and "not a readable YAML file" in str(e.value) and "line 2" in str(e.value)


BAD_CONFIGS = {
    "text": ("policy_steps: lots\n", "policy_steps: must be an integer >= 1, got 'lots'"),
    "fraction": ("policy_steps: 1.5\n", "policy_steps: must be an integer >= 1, got 1.5"),
    "negative": ("policy_steps: -5\n", "policy_steps: must be an integer >= 1, got -5"),
    "bool": ("eval_episodes: yes\n", "eval_episodes: must be an integer >= 1, got True"),
    "learning rate as text": ("learning_rate: 1e-3\n", "learning_rate: must be a finite number > 0, got '1e-3'"),
    "malformed YAML": ("policy_steps: [1\n", "not a readable YAML file"),
    "not a mapping": ("- policy_steps\n", "BCO overrides are a mapping"),
    "unknown key": ("epochs: 3\n", "unknown BCO settings ['epochs']"),
}


@pytest.mark.parametrize("command", ["eval", "sweep"])
@pytest.mark.parametrize("case", list(BAD_CONFIGS))
def test_a_bad_config_is_one_line_naming_file_and_key_and_nothing_is_written(tmp_path, monkeypatch, command, case):
    text, message = BAD_CONFIGS[case]
    (tmp_path / "bad.yaml").write_text(TINY_YAML + text if case not in ("malformed YAML", "not a mapping") else text)
    monkeypatch.chdir(tmp_path)
    args = ["eval", "identity", "--seeds", "1"] if command == "eval" else ["sweep", "--method", "identity"]
    result = runner.invoke(app, [*args, "--task", "D-R2R", "--config", "bad.yaml"], env={"COLUMNS": "400"})
    _one_line(result, f"bad.yaml: {message}")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]


@pytest.mark.parametrize(
    "args, message",
    [
        (["eval", "identity", "--task", "D-R2R", "--alpha", "-1"], "--alpha: must be an integer >= 0, got -1"),
        (
            ["eval", "identity", "--task", "D-R2R", "--seed-start", "-1"],
            "--seed-start: must be an integer >= 0, got -1",
        ),
        (["eval", "identity", "--task", "D-R2R", "--seeds", "0"], "--seeds: must be an integer >= 1, got 0"),
        (["render", "identity", "--task", "D-R2R", "--seed", "-1"], "--seed: must be an integer >= 0, got -1"),
        (
            ["render", "identity", "--task", "D-R2R", "--config", "bad.yaml"],
            "bad.yaml: policy_steps: must be an integer",
        ),
        (["diagnose", "D-R2R", "--seed", "-1"], "--seed: must be an integer >= 0, got -1"),
        (["diagnose", "D-R2R", "--alpha", "-2"], "--alpha: must be an integer >= 0, got -2"),
    ],
)
def test_a_bad_option_is_one_line_naming_it_and_nothing_is_written(tmp_path, monkeypatch, args, message):
    (tmp_path / "bad.yaml").write_text("policy_steps: -5\n")
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, args, env={"COLUMNS": "400"})
    _one_line(result, message)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]


# -- a method's name ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["NumberName", "EmptyName"])
def test_a_name_that_is_no_slug_is_refused_before_anything_runs(methods, name):
    with pytest.raises(MethodError, match="is not a slug"):
        resolve_method(f"strict_input_methods:{name}")
    before = _files(methods)
    shown = {"NumberName": "42", "EmptyName": "''"}[name]
    for args in (
        ["eval", f"strict_input_methods:{name}", "--task", "D-R2R", "--seeds", "1", "--config", "tiny.yaml"],
        [
            "sweep",
            "--method",
            f"strict_input_methods:{name}",
            "--task",
            "D-R2R",
            "--seeds",
            "1",
            "--config",
            "tiny.yaml",
        ],
    ):
        result = runner.invoke(app, args, env={"COLUMNS": "400"})
        _one_line(result, f"method 'strict_input_methods:{name}': its name {shown} is not a slug")
        assert _files(methods) == before


# -- nothing a method raises ends the process, but Ctrl-C ------------------------------------------
@pytest.mark.parametrize(
    "method, reason",
    [
        ("Exits", r"^exits on xDIO/D-R2R-v0: SystemExit: 3 \(.*strict_input_methods.py:\d+\)$"),
        ("Interrupts", r"^interrupts on xDIO/D-R2R-v0: KeyboardInterrupt \(.*strict_input_methods.py:\d+\)$"),
        ("MapExits", r"^map-exits on xDIO/D-R2R-v0: the map raised SystemExit: bye$"),
        ("Complex", r"^complex on xDIO/D-R2R-v0: the map returned complex128 values, expected real numbers"),
    ],
)
def test_a_method_that_exits_interrupts_or_maps_to_complex_is_a_failed_run(methods, method, reason):
    result = run(resolve_method(f"strict_input_methods:{method}"), "D-R2R", 0, config=TINY)
    assert result.status == "failed" and result.score is None and result.inference == {}
    assert re.search(reason, result.error), result.error


def test_eval_and_sweep_record_such_runs_as_failed_and_go_on(methods):
    """The process lives: eval writes every run, each failed with its reason, and exits 1 (a
    SystemExit(3) that escaped would make it 3, with no results file); so does a sweep."""
    specs = [f"strict_input_methods:{m}" for m in ("Exits", "Complex")]
    for spec in specs:
        result = runner.invoke(
            app,
            ["eval", spec, "--task", "D-R2R", "--seeds", "1", "--config", "tiny.yaml", "--out", "eval.json"],
            env={"COLUMNS": "400"},
        )
        assert result.exit_code == 1 and "run(s) failed" in result.output, result.output
        (run_,) = json.loads(Path("eval.json").read_text())["runs"]
        assert run_["status"] == "failed" and ("SystemExit: 3" in run_["error"] or "complex128" in run_["error"])
        Path("eval.json").unlink()
    result = runner.invoke(
        app,
        [
            "sweep",
            *(a for s in specs for a in ("--method", s)),
            "--task",
            "D-R2R",
            "--seeds",
            "1",
            "--config",
            "tiny.yaml",
            "--out-dir",
            "sweep",
        ],
        env={"COLUMNS": "400"},
    )
    assert result.exit_code == 1 and "2 run(s) failed" in result.output, result.output
    stored = [json.loads(p.read_text())["run"] for p in sorted(Path("sweep/store").glob("runs/*/*/*/seed-*.json"))]
    assert [(r["method"], r["status"]) for r in stored] == [("complex", "failed"), ("exits", "failed")]
    assert "complex128" in stored[0]["error"] and "SystemExit: 3" in stored[1]["error"]


@pytest.mark.parametrize("method", ["CtrlC", "CtrlCSwallowed"])
def test_the_users_own_ctrl_c_still_ends_the_evaluation(methods, method):
    """A real SIGINT while the method fits ends the run with KeyboardInterrupt, even where the
    method caught it and returned a map (an interrupted fit is no result); the handler the run
    found is in place again afterwards."""
    before = signal.getsignal(signal.SIGINT)
    with pytest.raises(KeyboardInterrupt):
        run(resolve_method(f"strict_input_methods:{method}"), "D-R2R", 0, config=TINY)
    assert signal.getsignal(signal.SIGINT) is before


def test_method_code_outside_the_main_thread_takes_every_keyboard_interrupt_for_the_methods():
    caught: list[BaseException] = []

    def worker() -> None:
        try:
            with method_code():
                raise KeyboardInterrupt
        except BaseException as e:  # noqa: BLE001 (what the guard let through)
            caught.append(e)

    thread = threading.Thread(target=worker)
    thread.start()
    thread.join()
    assert len(caught) == 1 and isinstance(caught[0], MethodExit) and caught[0].raised.__class__ is KeyboardInterrupt


def test_method_code_lets_exceptions_through_and_wraps_the_rest():
    with pytest.raises(ZeroDivisionError):
        with method_code():
            _ = 1 / 0
    with pytest.raises(MethodExit, match="^SystemExit: 3$"):
        with method_code():
            raise SystemExit(3)
    with pytest.raises(MethodExit, match="^GeneratorExit$"):
        with method_code():
            raise GeneratorExit


# -- a results file is resumed only by the spec that wrote it ---------------------------------------
@pytest.mark.parametrize("default_out", [False, True])
def test_another_spec_of_the_same_name_never_resumes_a_results_file(methods, default_out):
    target = Path("results/same.json") if default_out else Path("same.json")

    def eval_(cls: str, seeds: int):
        out = [] if default_out else ["--out", str(target)]
        return runner.invoke(
            app,
            [
                "eval",
                f"strict_input_methods:{cls}",
                "--task",
                "D-R2R",
                "--seeds",
                str(seeds),
                "--config",
                "tiny.yaml",
                *out,
            ],
            env={"COLUMNS": "400"},
        )

    assert eval_("SameA", 1).exit_code == 0
    before = _files(methods)
    _one_line(
        eval_("SameB", 2),
        f"{target} holds results of method spec 'strict_input_methods:SameA', not "
        "'strict_input_methods:SameB' (both named 'same')",
    )
    assert _files(methods) == before
    # the spec that wrote it resumes it as before
    assert eval_("SameA", 2).exit_code == 0
    assert [r["seed"] for r in json.loads(target.read_text())["runs"]] == [0, 1]


def test_a_writer_of_another_spec_never_merges_into_a_file(tmp_path):
    from xdio_bench.evaluation import results as results_io
    from xdio_bench.evaluation.protocol import RunResult

    out = tmp_path / "r.json"
    a = results_io.new_results("same", "pkg:A", {"settings": {}, "bco": {}})
    results_io.add_run(a, RunResult("same", "xDIO/D-R2R-v0", 0, status="failed", error="x"), out)
    before = out.read_bytes()
    b = results_io.new_results("same", "pkg:B", {"settings": {}, "bco": {}})
    with pytest.raises(results_io.ResultsError, match="another configuration"):
        results_io.add_run(b, RunResult("same", "xDIO/D-R2R-v0", 1, status="failed", error="y"), out)
    assert out.read_bytes() == before


def test_the_run_store_never_takes_a_run_of_another_spec_for_this_ones(tmp_path):
    """``pkg.mod:Cls`` and an entry point named ``pkg.mod.Cls`` share a folder name in the store:
    the second finds the first's run there and refuses it, rather than skip its own run."""
    from xdio_bench.experiments.store import RunStore, StoreError
    from xdio_bench.experiments.suites import make_unit

    store = RunStore(tmp_path / "store")
    settings = {"num_demos": None, "num_proxy": None, "alpha_iterations": 0, "overrides": {}}
    mine = make_unit("pkg.mod:Cls", "D-R2R", 0, settings)
    store.put(mine, {"status": "ok", "dataset_hashes": {}}, "cls", {}, {})
    assert store.get(mine).method == "pkg.mod:Cls"
    other = make_unit("pkg.mod.Cls", "D-R2R", 0, settings)
    assert store.path(other) == store.path(mine)
    with pytest.raises(StoreError, match="holds a run of method spec 'pkg.mod:Cls', not 'pkg.mod.Cls'"):
        store.todo([other], {})


def test_a_map_whose_output_converts_badly_is_a_failed_run_not_a_crash():
    """np.asarray of what the map returned runs inside the guard too (a ragged list here)."""

    class Ragged:
        name = "ragged"

        def fit(self, problem, *, seed):
            return lambda s: [[0.0] * 4, [0.0]] * (len(s) // 2)

    result = run(Ragged(), "D-R2R", 0, config=TINY)
    assert result.status == "failed" and "the map raised ValueError" in result.error


def test_a_sigint_outside_a_method_is_none_of_method_codes_business():
    """The guard's handler is in place only while the method's code runs."""
    before = signal.getsignal(signal.SIGINT)
    with method_code():
        assert signal.getsignal(signal.SIGINT) is not before
    assert signal.getsignal(signal.SIGINT) is before
