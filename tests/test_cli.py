"""The command line, driven through typer's CliRunner."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from xdio_bench.cli import app
from xdio_bench.data.store import file_key

runner = CliRunner()


def test_list_names_every_task_and_domain():
    from xdio_bench.tasks import DOMAINS, TASKS

    result = runner.invoke(app, ["list"], env={"COLUMNS": "200"})
    assert result.exit_code == 0
    for env_id in [t.env_id for t in TASKS.values()] + [d.env_id for d in DOMAINS.values()]:
        assert env_id in result.output, env_id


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


def test_data_build_check_names_a_differing_file_and_the_hosts(tmp_data_root):
    """A manifest whose recorded sha256 the regeneration does not give back: one line naming the
    file, the recorded build host's CPU capability and this one's, exit 2, nothing rewritten."""
    from xdio_bench.seeding import host, host_label

    manifest_path = tmp_data_root / "manifest.json"
    manifest = json.loads(manifest_path.read_text())
    manifest["files"][file_key("Reacher3", "wall-N")]["sha256"] = "0" * 64
    manifest["files"][file_key("Reacher3", "wall-N")]["cpu_capability"] = "AVX512"
    manifest_path.write_text(json.dumps(manifest))
    before = {p: p.read_bytes() for p in tmp_data_root.rglob("*") if p.is_file()}
    result = runner.invoke(app, ["data", "build", "Reacher3", "--task", "wall-N", "--check"], env={"COLUMNS": "400"})
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "differs from the manifest: Reacher3/wall-N.npz" in result.output
    assert "of the build: AVX512 (vendor not recorded)" in result.output
    assert f"of this machine: {host_label(host())}" in result.output
    assert {p: p.read_bytes() for p in tmp_data_root.rglob("*") if p.is_file()} == before
    # a malformed capability (not a string) is shown as it is, still in one line
    manifest["files"][file_key("Reacher3", "wall-N")]["cpu_capability"] = ["AVX", 2]
    manifest_path.write_text(json.dumps(manifest))
    result = runner.invoke(app, ["data", "build", "Reacher3", "--task", "wall-N", "--check"], env={"COLUMNS": "400"})
    assert result.exit_code == 2 and "Traceback" not in result.output and "of the build: ['AVX', 2]" in result.output


def test_experts_evaluate_writes_the_table_evaluate_expert_computes(tmp_path):
    """The file holds, per task of the domain, what the library function gives for the same
    episodes (the analytic arm succeeds on every one)."""
    from xdio_bench.experts import evaluate_expert
    from xdio_bench.tasks import get_domain

    out = tmp_path / "t.json"
    result = runner.invoke(app, ["experts", "evaluate", "Reacher2", "--episodes", "5", "--out", str(out)])
    assert result.exit_code == 0, result.output
    table = json.loads(out.read_text())
    assert (table["domain"], table["noise_std"], table["policy"]) == ("Reacher2", 0.0, "expert")
    assert table["tasks"] == evaluate_expert("Reacher2", 5)
    assert set(table["tasks"]) == set(get_domain("Reacher2").tasks)
    assert all(row["success_rate"] == 1.0 and row["n_episodes"] == 5 for row in table["tasks"].values())


def test_a_task_no_one_uses_is_refused_by_name_and_nothing_is_built(tmp_path):
    from xdio_bench.data.store import load_manifest

    before = load_manifest()
    result = runner.invoke(app, ["data", "build", "HalfCheetah", "--task", "detour-45"], env={"COLUMNS": "300"})
    assert result.exit_code == 2 and "--task detour-45" in result.output and "Traceback" not in result.output
    assert load_manifest() == before
    result = runner.invoke(app, ["experts", "evaluate", "Ant4", "--task", "arc-46"], env={"COLUMNS": "300"})
    assert result.exit_code == 2 and "--task arc-46: not a task of Ant4" in result.output


def test_experts_evaluate_one_task(tmp_path):
    out = tmp_path / "t.json"
    result = runner.invoke(
        app, ["experts", "evaluate", "Reacher2", "--task", "corner-NE", "--episodes", "3", "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    assert list(json.loads(out.read_text())["tasks"]) == ["corner-NE"]


def _tiny_config(tmp_path) -> str:
    """A BCO override file small enough for a test's runs."""
    (tmp_path / "tiny.yaml").write_text(
        "exploration_steps: 1000\ninverse_steps: 50\npolicy_steps: 50\neval_episodes: 2\n"
    )
    return str(tmp_path / "tiny.yaml")


def _tiny_results(tmp_path):
    out = tmp_path / "mm.json"
    result = runner.invoke(
        app,
        [
            "eval",
            "moment-matching",
            "--task",
            "V-R2R",
            "--seeds",
            "2",
            "--config",
            _tiny_config(tmp_path),
            "--out",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    return out


def write_card(folder, name: str, method: str, data: str = "proxy-tasks", protocol: str = "anonymous") -> str:
    """A valid method card for entry ``name`` (leaderboard/SCHEMA.md)."""
    path = folder / f"{name}.card.yaml"
    path.write_text(
        f"name: {name}\nmethod: {method}\nversion: '1.0'\nauthors: [Tester]\n"
        f"code_url: https://example.org/code\ncommit: '0123abc'\nlicence: MIT\ndata: [{data}]\n"
        f"protocol: {protocol}\n"
    )
    return str(path)


def test_submit_and_leaderboard(tmp_path):
    out = _tiny_results(tmp_path)
    board = tmp_path / "board"
    card = write_card(tmp_path, "moment-matching", "moment-matching")
    result = runner.invoke(app, ["submit", str(out), "--card", card, "--board", str(board)])
    assert result.exit_code == 0, result.output
    assert (board / "results" / "moment-matching.json").exists() and (board / "cards" / "moment-matching.yaml").exists()
    table = runner.invoke(app, ["leaderboard", "--board", str(board)])
    # a run with BCO overrides (the tiny config) is not the protocol's setting: listed, not ranked
    main, other = table.output.split("Other settings")
    assert table.exit_code == 0 and "moment-matching" not in main
    assert "| moment-matching (overrides eval_episodes=2" in other and "n=2" in other


def _submit(out, tmp_path):
    card = write_card(tmp_path, "moment-matching", "moment-matching")
    return runner.invoke(
        app, ["submit", str(out), "--card", card, "--board", str(tmp_path / "b")], env={"COLUMNS": "300"}
    )


def test_submit_rejects_a_tampered_results_file(tmp_path):
    import json

    out = _tiny_results(tmp_path)
    original = out.read_text()
    results = json.loads(original)
    results["summary"]["xDIO/V-R2R-v0"]["mean"] += 0.5  # a claimed score the runs do not support
    out.write_text(json.dumps(results))
    result = _submit(out, tmp_path)
    assert result.exit_code == 2 and "does not follow from its runs" in result.output
    results["summary"]["xDIO/V-R2R-v0"]["mean"] -= 0.5
    results["dataset_hashes"]["Reacher2/wall-E.npz"] = "0" * 64
    out.write_text(json.dumps(results))
    result = _submit(out, tmp_path)
    assert result.exit_code == 2 and "dataset_hashes.Reacher2/wall-E.npz is not the dataset" in result.output
    results = json.loads(original)
    key = next(iter(results["runs"][1]["dataset_hashes"]))
    results["runs"][1]["dataset_hashes"][key] = "0" * 64  # one stale run; the file's own list is right
    out.write_text(json.dumps(results))
    result = _submit(out, tmp_path)
    assert result.exit_code == 2 and f"(xDIO/V-R2R-v0 seed 1): was built from a {key}" in result.output


def _tiny_sweep(tmp_path, *args: str) -> list[str]:
    """``xdio-bench sweep`` arguments on D-R2R with a tiny BCO budget, into ``tmp_path``."""
    return ["sweep", *args, "--task", "D-R2R", "--config", _tiny_config(tmp_path), "--out-dir", str(tmp_path)]


def test_sweep_writes_one_file_per_method_and_resumes(tmp_path):
    args = _tiny_sweep(tmp_path, "--method", "identity", "--method", "random", "--seeds", "1")
    assert runner.invoke(app, args).exit_code == 0
    # the tiny BCO budget names the entries <method>-bco<hash> (never the method's own file)
    (identity,), (random,) = tmp_path.glob("identity-bco*.json"), tmp_path.glob("random-bco*.json")
    first = identity.read_text()
    again = runner.invoke(app, args)
    assert again.exit_code == 0
    import json

    assert json.loads(identity.read_text())["runs"] == json.loads(first)["runs"] and random.exists()


def test_sweep_seed_start_runs_only_its_seeds(tmp_path):
    """Two sweeps over disjoint seeds (as parallel sweeps run them side by side)."""
    import json

    args = _tiny_sweep(tmp_path, "--method", "identity", "--seed-start", "3", "--seeds", "2")
    assert runner.invoke(app, args).exit_code == 0
    (identity,) = tmp_path.glob("identity-bco*.json")
    assert sorted(r["seed"] for r in json.loads(identity.read_text())["runs"]) == [3, 4]


def _entry(name, method, means, oracle=False, **settings):
    """A validated-looking entry with the given per-task means (one seed, one split)."""
    from xdio_bench.leaderboard import Entry

    config = {
        "settings": {
            "num_demos": None,
            "num_proxy": None,
            "alpha_iterations": 0,
            "overrides": {},
            "protocol": "anonymous",
            **settings,
        }
    }
    summary = {
        task: {
            "mean": m,
            "std": 0.0,
            "iqm": m,
            "iqm_ci_low": m,
            "iqm_ci_high": m,
            "success_rate": 1.0,
            "n_seeds": 1,
            "n_failed": 0,
            "map_error": None,
        }
        for task, m in means.items()
    }
    return Entry(
        name,
        {"method": method, "config": config, "runs": []},
        None,
        oracle,
        summary,
        {task: {0: [m]} for task, m in means.items()},
    )


def test_the_headroom_rule_is_the_one_rule_of_what_the_board_ranks():
    """A task whose ceiling beats the best learning-free map by less than HEADROOM_MARGIN is
    marked †, shown and never ranked; one with room is ranked; one without a ceiling stays open."""
    from xdio_bench.leaderboard import Board, render_markdown, table_rows, untested_tasks

    v, vc, m = "xDIO/V-R2R-v0", "xDIO/VC-R2R-v0", "xDIO/M-R2R-v0"
    board = Board(
        {
            "ground-truth": _entry("ground-truth", "ground-truth", {v: 1.0, vc: 1.0}, True),
            "self-demo-k200": _entry("self-demo-k200", "self-demo", {v: 1.0, vc: 1.0, m: 1.0}, True, num_demos=200),
            "moment-matching": _entry("moment-matching", "moment-matching", {v: 0.75, vc: 0.69, m: 0.2}),
            "cca": _entry("cca", "cca", {v: 0.9, vc: 0.8, m: 0.5}),
        }
    )
    assert set(untested_tasks(board)) == {v}  # 1.0 - 0.75 < 0.3; VC: 0.31 of room; M: no ceiling yet
    assert board.verdicts() == {v: False, vc: True, m: None}
    table = render_markdown(board)
    assert "V-R2R-v0 †" in table and "VC-R2R-v0 †" not in table and "M-R2R-v0 †" not in table
    why = {(r["entry"], r["task"]): r["not_ranked_because"] for r in table_rows(board)}
    assert why[("cca", v)] == "the task does not test correspondence (headroom < 0.3)"
    # these one-seed fakes are held back by their seeds alone, not by the task
    assert why[("cca", vc)] == why[("cca", m)] == "1 seeds (ranking needs 10)"
    assert why[("ground-truth", vc)].startswith("oracle")  # never ranked


def test_leaderboard_ranks_only_the_protocols_own_setting():
    from xdio_bench.leaderboard import Board, render_markdown

    m = {"xDIO/M-R2R-v0": 0.5}
    table = render_markdown(
        Board(
            {
                "cca": _entry("cca", "cca", m),
                "cca-m1": _entry("cca-m1", "cca", m, num_proxy=1),
                "xdio-k5": _entry("xdio-k5", "xdio", m, num_demos=5),
                "xdio-alpha2": _entry("xdio-alpha2", "xdio", m, alpha_iterations=2),
            }
        )
    )
    main, other = table.split("Other settings")
    main = main.split("| entry |", 1)[1]
    assert "| cca |" in main and "M=1" not in main and "xdio" not in main
    assert "| cca-m1 (M=1) |" in other and "| xdio-k5 (K=5) |" in other and "| xdio-alpha2 (BCO(α)=2) |" in other


def test_the_shipped_leaderboard_validates_and_its_table_is_current():
    """Every entry in leaderboard/ (results and card) validates with every figure recomputed (a
    rebuilt dataset makes the runs built from the old one fail here until they are rerun), and
    leaderboard/README.md is the table those entries render to."""
    from pathlib import Path

    from xdio_bench.leaderboard import collect, render_markdown

    root = Path(__file__).resolve().parents[1] / "leaderboard"
    board = collect(root)
    assert board.entries, "no shipped leaderboard entries"
    assert not board.invalid, board.invalid
    assert {p.stem for p in (root / "cards").glob("*.yaml")} == set(board.entries), "a card without an entry"
    assert (root / "README.md").read_text() == render_markdown(board)


def test_the_board_is_the_repositorys_whatever_the_working_directory(tmp_path, monkeypatch):
    """Run from an empty folder, `leaderboard` still reads the repository's entries; where the
    package sits in no checkout, it says so in one line and exits 2 (never an empty board, 0)."""
    import xdio_bench.paths as paths

    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["leaderboard"], env={"COLUMNS": "400"})
    assert result.exit_code == 0 and "| moment-matching-named |" in result.output
    monkeypatch.setattr(paths, "repo_root", lambda: None)
    result = runner.invoke(app, ["leaderboard"], env={"COLUMNS": "400"})
    assert result.exit_code == 2 and "no leaderboard/ folder beside the installed xdio_bench" in result.output
    assert "Traceback" not in result.output


@pytest.mark.parametrize(
    "args, culprit",
    [
        (
            ["eval", "identity", "--task", "V-R2R", "--protocol", "peeking"],
            "--protocol must be one of anonymous, named",
        ),
        (["sweep", "--method", "identity", "--task", "V-R2R", "--protocol", "peeking"], "--protocol"),
        (
            ["collect", "STORE", "--out", "OUT", "--suite", "smoke", "--protocol", "peeking"],
            "--protocol must be one of",
        ),
        (["collect", "STORE", "--out", "OUT", "--protocol", "named"], "--protocol needs --suite"),
    ],
)
def test_a_bad_protocol_is_one_line_and_writes_nothing(tmp_path, monkeypatch, args, culprit):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "STORE").mkdir()
    result = runner.invoke(app, args, env={"COLUMNS": "300"})
    assert result.exit_code == 2 and culprit in result.output, result.output
    assert "Traceback" not in result.output and len(result.output.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["STORE"]


def test_a_task_is_saturated_only_where_every_paper_method_is_near_its_ranked_ceiling():
    from xdio_bench.leaderboard import Board, headroom

    vc, m = "xDIO/VC-R2R-v0", "xDIO/M-A2A-v0"
    near = {vc: 0.97, m: 0.02}
    entries = {
        "ground-truth": _entry("ground-truth", "ground-truth", {vc: 1.0, m: 0.03}, True),
        **{n: _entry(n, n, near) for n in ("xdio", "cca", "if")},
    }
    assert not headroom(Board(dict(entries)))[vc].saturated  # cyclegan not run yet: open
    entries["cyclegan"] = _entry("cyclegan", "cyclegan", near)
    room = headroom(Board(dict(entries)))
    assert room[vc].saturated and not room[m].saturated  # M-A2A: near a ceiling of 0.03 is no feat
    entries["cyclegan"] = _entry("cyclegan", "cyclegan", {vc: 0.9})
    assert not headroom(Board(dict(entries)))[vc].saturated
    # each track on its own: the named track has none of these entries
    assert not headroom(Board(dict(entries)), "named")[vc].saturated
