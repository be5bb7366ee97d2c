"""The command line, driven through typer's CliRunner."""

from __future__ import annotations

from typer.testing import CliRunner

from xdio_bench.cli import app
from xdio_bench.data.store import file_key

runner = CliRunner()


def test_list_names_every_task():
    result = runner.invoke(app, ["list"], env={"COLUMNS": "200"})
    assert result.exit_code == 0
    for name in ("xDIO/D-R2R-v0", "xDIO/V-R2R-v0", "xDIO/V-R2W-v0", "xDIO/M-R2R-v0", "xDIO/Reacher3-v0"):
        assert name in result.output


def test_data_verify_passes_on_shipped_data_and_fails_on_corruption(tmp_data_root):
    assert runner.invoke(app, ["data", "verify"]).exit_code == 0
    path = tmp_data_root / file_key("Reacher2", "corner-NE")
    payload = bytearray(path.read_bytes())
    payload[100] ^= 0xFF
    path.write_bytes(bytes(payload))
    result = runner.invoke(app, ["data", "verify"], env={"COLUMNS": "300"})
    assert result.exit_code == 1
    assert "Reacher2/corner-NE.npz" in result.output


def test_unknown_domain_is_one_line_and_nonzero():
    result = runner.invoke(app, ["data", "build", "Reacher9"], env={"COLUMNS": "300"})
    assert result.exit_code == 2
    assert "unknown domain 'Reacher9'" in result.output and "Traceback" not in result.output


def test_data_build_check_reproduces_a_domain():
    result = runner.invoke(app, ["data", "build", "Reacher3", "--check"])
    assert result.exit_code == 0, result.output
    assert "reproduce" in result.output


def test_experts_evaluate_writes_a_table(tmp_path):
    out = tmp_path / "t.json"
    result = runner.invoke(app, ["experts", "evaluate", "Reacher2", "--episodes", "5", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert out.exists()


def _tiny_config(tmp_path) -> str:
    """A BCO override file small enough for a test's runs."""
    (tmp_path / "tiny.yaml").write_text("exploration_steps: 1000\ninverse_steps: 50\npolicy_steps: 50\n"
                                        "eval_episodes: 2\n")
    return str(tmp_path / "tiny.yaml")


def _tiny_results(tmp_path):
    out = tmp_path / "mm.json"
    result = runner.invoke(app, ["eval", "moment-matching", "--task", "V-R2R", "--seeds", "2",
                                 "--config", _tiny_config(tmp_path), "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out


def test_submit_and_leaderboard(tmp_path):
    out = _tiny_results(tmp_path)
    board = tmp_path / "board"
    assert runner.invoke(app, ["submit", str(out), "--board", str(board)]).exit_code == 0
    assert (board / "moment-matching.json").exists()
    table = runner.invoke(app, ["leaderboard", "--board", str(board)])
    # a run with BCO overrides (the tiny config) is not the protocol's setting: listed, not ranked
    main, other = table.output.split("Other settings")
    assert table.exit_code == 0 and "moment-matching" not in main
    assert "| moment-matching (overrides eval_episodes=2" in other and "n=2" in other


def test_submit_rejects_a_tampered_results_file(tmp_path):
    import json

    out = _tiny_results(tmp_path)
    original = out.read_text()
    results = json.loads(original)
    results["summary"]["xDIO/V-R2R-v0"]["mean"] += 0.5  # a claimed score the runs do not support
    out.write_text(json.dumps(results))
    result = runner.invoke(app, ["submit", str(out), "--board", str(tmp_path / "b")], env={"COLUMNS": "300"})
    assert result.exit_code == 2 and "does not follow from its runs" in result.output
    results["summary"]["xDIO/V-R2R-v0"]["mean"] -= 0.5
    results["dataset_hashes"]["Reacher2/wall-E.npz"] = "0" * 64
    out.write_text(json.dumps(results))
    result = runner.invoke(app, ["submit", str(out), "--board", str(tmp_path / "b")], env={"COLUMNS": "300"})
    assert result.exit_code == 2 and "Reacher2/wall-E.npz is not the one" in result.output
    results = json.loads(original)
    key = next(iter(results["runs"][1]["dataset_hashes"]))
    results["runs"][1]["dataset_hashes"][key] = "0" * 64  # one stale run; the file's own list is right
    out.write_text(json.dumps(results))
    result = runner.invoke(app, ["submit", str(out), "--board", str(tmp_path / "b")], env={"COLUMNS": "300"})
    assert result.exit_code == 2 and f"run xDIO/V-R2R-v0 seed 1 was built from a {key}" in result.output


def _tiny_sweep(tmp_path, *args: str) -> list[str]:
    """``xdio-bench sweep`` arguments on D-R2R with a tiny BCO budget, into ``tmp_path``."""
    return ["sweep", *args, "--task", "D-R2R", "--config", _tiny_config(tmp_path), "--out-dir", str(tmp_path)]


def test_merge_drop_stale_leaves_out_the_runs_of_rebuilt_data(tmp_path):
    import json

    out = _tiny_results(tmp_path)
    results = json.loads(out.read_text())
    key = next(iter(results["runs"][1]["dataset_hashes"]))
    results["runs"][1]["dataset_hashes"][key] = "0" * 64  # as if built before the file was rebuilt
    out.write_text(json.dumps(results))
    board = str(tmp_path / "b")
    kept, dropped = tmp_path / "kept.json", tmp_path / "dropped.json"
    assert runner.invoke(app, ["merge", str(out), "--out", str(kept)]).exit_code == 0
    assert runner.invoke(app, ["submit", str(kept), "--board", board]).exit_code == 2  # the stale run stays
    result = runner.invoke(app, ["merge", str(out), "--drop-stale", "--out", str(dropped)], env={"COLUMNS": "300"})
    assert result.exit_code == 0 and "left out 1 stale run(s)" in result.output and "V-R2R-v0 seed 1" in result.output
    merged = json.loads(dropped.read_text())
    assert [r["seed"] for r in merged["runs"]] == [0] and merged["summary"]["xDIO/V-R2R-v0"]["n_seeds"] == 1
    assert merged["dropped_stale"] == [{"task": "xDIO/V-R2R-v0", "seed": 1}]
    assert runner.invoke(app, ["submit", str(dropped), "--board", board]).exit_code == 0


def test_sweep_writes_one_file_per_method_and_resumes(tmp_path):
    args = _tiny_sweep(tmp_path, "--method", "identity", "--method", "random", "--seeds", "1")
    assert runner.invoke(app, args).exit_code == 0
    first = (tmp_path / "identity.json").read_text()
    again = runner.invoke(app, args)
    assert again.exit_code == 0
    import json

    assert json.loads((tmp_path / "identity.json").read_text())["runs"] == json.loads(first)["runs"]
    assert (tmp_path / "random.json").exists()


def test_sweep_seed_start_runs_only_its_seeds(tmp_path):
    """Two sweeps over disjoint seeds (as parallel sweeps run them side by side)."""
    import json

    args = _tiny_sweep(tmp_path, "--method", "identity", "--seed-start", "3", "--seeds", "2")
    assert runner.invoke(app, args).exit_code == 0
    assert sorted(r["seed"] for r in json.loads((tmp_path / "identity.json").read_text())["runs"]) == [3, 4]


def test_leaderboard_marks_tasks_a_no_learning_reference_solves():
    from xdio_bench.leaderboard import render_markdown, trivial_tasks

    def entry(method, mean, k=None):
        return {"method": method, "config": {"settings": {"num_demos": k}},
                "summary": {"xDIO/V-R2R-v0": {"mean": mean, "std": 0.0, "success_rate": 1.0, "n_seeds": 1},
                            "xDIO/M-R2R-v0": {"mean": 0.2, "std": 0.0, "success_rate": 0.1, "n_seeds": 1}}}

    entries = {"self-demo-k200": entry("self-demo", 1.0, 200), "moment-matching": entry("moment-matching", 0.97),
               "self-demo-k5": entry("self-demo", 0.1, 5)}
    entries["self-demo-k200"]["summary"]["xDIO/M-R2R-v0"]["mean"] = 1.0
    assert trivial_tasks(entries) == {"xDIO/V-R2R-v0": "moment-matching"}
    assert "V-R2R-v0 †" in render_markdown(entries) and "M-R2R-v0 †" not in render_markdown(entries)


def test_leaderboard_ranks_only_the_protocols_own_setting():
    from xdio_bench.leaderboard import render_markdown

    def entry(method, **settings):
        return {"method": method, "config": {"settings": {"num_demos": None, "num_proxy": None,
                                                          "alpha_iterations": 0, "overrides": {}, **settings}},
                "summary": {"xDIO/M-R2R-v0": {"mean": 0.5, "std": 0.0, "success_rate": 0.5, "n_seeds": 1}}}

    table = render_markdown({"cca": entry("cca"), "cca-m1": entry("cca", num_proxy=1),
                             "xdio-k5": entry("xdio", num_demos=5), "xdio-alpha2": entry("xdio", alpha_iterations=2)})
    main, other = table.split("Other settings")
    assert "| cca |" in main and "M=1" not in main and "xdio" not in main
    assert "| cca (M=1) |" in other and "| xdio (K=5) |" in other and "| xdio (BCO(α)=2) |" in other


def test_the_shipped_leaderboard_validates_and_its_table_is_current():
    """Every entry in leaderboard/results stands on the shipped datasets (a rebuilt dataset makes
    the runs built from the old one fail here until they are rerun), and leaderboard/README.md is
    the table those entries render to."""
    from pathlib import Path

    from xdio_bench.leaderboard import collect, render_markdown

    root = Path(__file__).resolve().parents[1] / "leaderboard"
    entries = collect(root / "results")
    assert entries, "no shipped leaderboard entries"
    assert (root / "README.md").read_text() == render_markdown(entries)
