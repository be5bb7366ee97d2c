"""Experiments as data (xdio_bench.experiments): suites, the run store, collect, the executors
(in-process and Ray), and what survives killed workers, killed drivers and concurrent writers."""

from __future__ import annotations

import copy
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from xdio_bench.cli import app
from xdio_bench.experiments.collect import collect
from xdio_bench.experiments.executor import run_units
from xdio_bench.experiments.store import RunStore, import_results
from xdio_bench.experiments.suites import Setting, expand, grid, load_suite

ROOT = Path(__file__).resolve().parents[1]
BOARD = ROOT / "leaderboard" / "results"
XDIO_BENCH = str(Path(sys.executable).parent / "xdio-bench")
TINY = {"exploration_steps": 1000, "inverse_steps": 50, "policy_steps": 50, "eval_episodes": 2}
runner = CliRunner()


def _tiny_config(tmp_path: Path) -> str:
    path = tmp_path / "tiny.yaml"
    path.write_text("".join(f"{k}: {v}\n" for k, v in TINY.items()))
    return str(path)


def _stored(store: Path) -> dict[str, bytes]:
    return {str(p.relative_to(store)): p.read_bytes() for p in sorted(store.glob("runs/*/*/*/seed-*.json"))}


def _declares(units, path: Path, every_task: bool = True, dials=()) -> None:
    shipped = json.loads(path.read_text())
    mine = [u for u in units if u.entry == path.stem]
    assert {(u.method, json.dumps(u.settings, sort_keys=True)) for u in mine} == {
        (shipped["method_spec"], json.dumps(shipped["config"]["settings"], sort_keys=True))
    }, path.stem
    levels = {u.task for u in dials} - {u.task for u in units}  # the dials' own levels
    held = {(r["task"].split("/")[1].removesuffix("-v0"), r["seed"]) for r in shipped["runs"]}
    on_levels = {h for h in held if h[0] in levels}
    assert on_levels <= {(u.task, u.seed) for u in dials if u.entry == path.stem}, path.stem
    held -= on_levels
    declared = {(u.task, u.seed) for u in mine}
    assert held <= declared, path.stem
    if every_task:
        assert {t for t, _ in held} == {t for t, _ in declared}, path.stem


def test_the_paper_suite_names_every_shipped_entry_with_its_method_and_settings():
    """`paper` in the named protocol declares exactly the leaderboard's named entries (the
    ceilings and self-demo among them), each with the entry's method spec and settings, on the
    tasks its runs cover and at least the seeds they hold; every anonymous entry is one of
    `paper`'s or `after-paper`'s own (anonymous) entries, with its settings, on seeds it declares
    (an anonymous entry may cover fewer tasks while its runs are under way: docs/headroom.md)."""
    from xdio_bench.experiments.suites import in_protocol

    # the dials suite declares the runs an entry holds on the dials' own levels (docs/dials.md)
    named = expand(in_protocol(load_suite("paper"), "named"))
    # the later methods' entries come from after-paper, their dial curves from the dials suite
    # with --method (gw at 5 seeds: a run takes over two minutes here)
    anonymous = expand(load_suite("paper")) + expand(load_suite("after-paper"))
    dials = (
        expand(load_suite("dials"))
        + expand(load_suite("dials"), methods=["tcc"])
        + expand(load_suite("dials"), methods=["gw"], seeds=list(range(5)))
    )
    board = {p.stem: p for p in BOARD.glob("*.json")}
    is_named = {n: "protocol" not in json.loads(p.read_text())["config"]["settings"] for n, p in board.items()}
    assert {u.entry for u in named} == {n for n, named_entry in is_named.items() if named_entry}
    for name, path in board.items():
        if is_named[name]:
            _declares(named, path, dials=dials)
        else:
            assert name in {u.entry for u in anonymous}, name
            _declares(anonymous, path, every_task=False, dials=dials)


def test_method_replaces_a_suites_methods_and_leaves_out_its_reference_groups():
    units = expand(load_suite("table1"), methods=["my_pkg.mod:Mine"])
    assert {u.method for u in units} == {"my_pkg.mod:Mine"} and {u.entry for u in units} == {"my_pkg.mod.Mine"}
    assert {u.task for u in units} == {
        "V-R2R",
        "V-R2W",
        "VC-R2R",
        "VC-R2W",
        "D-R2R",
        "M-R2R",
        "M-A2A",
        "M-A2C",
        "M-A2A-v1",
        "M-A2C-v1",
    }
    assert len(units) == 100  # 10 tasks x 10 seeds, once each though several groups name a task
    figures = expand(load_suite("figures"), methods=["mine"], tasks=["M-R2R"], seeds=[0])
    assert sorted(u.entry for u in figures) == ["mine-k20", "mine-k5", "mine-m1", "mine-m2", "mine-m3"]


def test_a_suite_may_say_all_tasks(tmp_path):
    """`all` is the board's tasks (a dial's own levels are named, as the dials suite does)."""
    from xdio_bench.tasks import board_tasks

    path = tmp_path / "mine.yaml"
    path.write_text("name: mine\ngroups:\n  - methods: [identity]\n    tasks: all\n    seeds: [3]\n")
    assert [u.task for u in expand(load_suite(path))] == [t.key for t in board_tasks()]


def test_a_kind_stands_for_the_registrys_entries_of_that_kind(tmp_path):
    from xdio_bench import entries

    path = tmp_path / "mine.yaml"
    path.write_text("name: mine\ngroups:\n  - methods: [kind:paper, random]\n    tasks: [V-R2R]\n    seeds: 1\n")
    assert [u.method for u in expand(load_suite(path))] == [*entries.names("paper"), "random"]
    assert ["xdio", "cca", "if", "cyclegan"] in [g.methods for g in load_suite("table1").groups]


def test_suites_lists_what_ships():
    for args in (["suites"], ["sweep", "--suite", "list"]):
        result = runner.invoke(app, args, env={"COLUMNS": "200"})
        assert result.exit_code == 0 and "table1" in result.output and "figures" in result.output


MALFORMED = {
    "unknown suite": (None, "unknown suite 'no-such-suite'"),
    "not YAML": ("groups: [\n", "not a readable YAML file"),
    "not a mapping": ("- 1\n- 2\n", "a suite is a mapping"),
    "unknown key": ("groups:\n  - methods: [identity]\n    colour: red\n", "groups.0.colour: Extra inputs"),
    "no methods": ("groups:\n  - methods: []\n", "groups.0.methods"),
    "bad seeds": ("groups:\n  - methods: [identity]\n    seeds: 0\n", "a seed count must be at least 1"),
    "unknown task": ("groups:\n  - methods: [identity]\n    tasks: [V-R2X]\n", "unknown task 'V-R2X'"),
    "unknown BCO setting": ("groups:\n  - methods: [identity]\n    bco: {epochs: 3}\n", "unknown BCO settings"),
    "K out of range": ("groups:\n  - methods: [identity]\n    settings: [{num_demos: 500}]\n", "num_demos"),
    "K beyond the task's files": (
        "groups:\n  - methods: [identity]\n    tasks: [V-R2R]\n    settings: [{num_demos: 300}]\n",
        "num_demos 300: V-R2R's files hold 200 demos a task",
    ),
    "includes itself": ("include: [self.yaml]\ngroups: []\n", "includes itself"),
    "unknown protocol": (
        "groups:\n  - methods: [identity]\n    settings: [{protocol: peeking}]\n",
        "groups.0.settings.0.protocol",
    ),
    # a suite's bco: goes through --config's checks, its settings and seeds are strict integers
    "BCO value of the wrong type": (
        "groups:\n  - methods: [identity]\n    bco: {policy_steps: lots}\n",
        "groups.0.bco: Value error, policy_steps: must be an integer >= 1, got 'lots'",
    ),
    "BCO value out of range": (
        "groups:\n  - methods: [identity]\n    bco: {learning_rate: -0.1}\n",
        "learning_rate: must be a finite number > 0, got -0.1",
    ),
    "K as text": (
        "groups:\n  - methods: [identity]\n    settings: [{num_demos: '5'}]\n",
        "groups.0.settings.0.num_demos: Input should be a valid integer",
    ),
    "alpha as a bool": (
        "groups:\n  - methods: [identity]\n    settings: [{alpha_iterations: true}]\n",
        "groups.0.settings.0.alpha_iterations: Input should be a valid integer",
    ),
    "seeds as a float": ("groups:\n  - methods: [identity]\n    seeds: 2.0\n", "groups.0.seeds"),
    "an unknown kind": ("groups:\n  - methods: [kind:papers]\n", "'kind:papers': no such kind; valid: learning-free"),
}


@pytest.mark.parametrize("case", list(MALFORMED))
def test_a_malformed_suite_is_one_red_line_and_exit_2(tmp_path, case):
    text, message = MALFORMED[case]
    target = "no-such-suite"
    if text is not None:
        target = str(tmp_path / "self.yaml")
        Path(target).write_text(text)
    result = runner.invoke(app, ["sweep", "--suite", target, "--out-dir", str(tmp_path)], env={"COLUMNS": "400"})
    assert result.exit_code == 2, result.output
    assert message in result.output and "Traceback" not in result.output
    assert result.output.strip().startswith("error:") and len(result.output.strip().splitlines()) == 1


def test_a_store_that_is_a_file_and_a_missing_store_are_user_errors(tmp_path):
    afile = tmp_path / "store"
    afile.write_text("")
    for args in (
        ["sweep", "--method", "identity", "--task", "D-R2R", "--store", str(afile)],
        ["collect", str(afile), "--out", str(tmp_path / "o")],
        ["collect", str(tmp_path / "nothing"), "--out", str(tmp_path / "o")],
    ):
        result = runner.invoke(app, args, env={"COLUMNS": "400"})
        assert result.exit_code == 2 and "Traceback" not in result.output, result.output
        assert str(afile) in result.output or "nothing" in result.output


def test_collect_rebuilds_an_entry_from_its_imported_runs_and_leaves_out_stale_ones(tmp_path):
    """store-import a shipped entry, collect it back: the same runs, summary and configuration,
    and it passes the leaderboard's validation; a run whose data changed since is listed and
    left out, as `merge --drop-stale` did."""
    from xdio_bench.leaderboard import validate

    store, out = tmp_path / "store", tmp_path / "out"
    result = runner.invoke(app, ["store-import", str(BOARD / "cca-k5-named.json"), "--store", str(store)])
    assert result.exit_code == 0 and "10 run(s) stored" in result.output, result.output
    assert (
        "0 run(s) stored, 10 already there"
        in runner.invoke(app, ["store-import", str(BOARD / "cca-k5-named.json"), "--store", str(store)]).output
    )
    result = runner.invoke(
        app,
        ["collect", str(store), "--out", str(out), "--suite", "figures", "--protocol", "named"],
        env={"COLUMNS": "400"},
    )
    assert result.exit_code == 0, result.output
    assert "not in the store yet:" in result.output and "cca-k20-named (10 runs)" in result.output
    assert sorted(p.name for p in out.glob("*.json")) == ["cca-k5-named.json"]
    built, shipped = validate(out / "cca-k5-named.json").results, json.loads((BOARD / "cca-k5-named.json").read_text())
    for key in ("method", "method_spec", "config", "summary", "dataset_hashes"):
        assert built[key] == shipped[key], key
    assert built["runs"] == sorted(shipped["runs"], key=lambda r: (r["task"], r["seed"]))

    seed3 = next(store.glob("runs/cca/M-R2R/*/seed-3.json"))
    record = json.loads(seed3.read_text())
    record["run"]["dataset_hashes"][next(iter(record["run"]["dataset_hashes"]))] = "0" * 64
    seed3.write_text(json.dumps(record))
    result = runner.invoke(app, ["collect", str(store), "--out", str(out)], env={"COLUMNS": "400"})
    assert result.exit_code == 0 and "left out 1 stale run(s)" in result.output and "M-R2R seed 3" in result.output
    assert [r["seed"] for r in validate(out / "cca-k5-named.json").results["runs"]] == [0, 1, 2, 4, 5, 6, 7, 8, 9]


def test_sweep_stores_each_run_once_and_a_rerun_runs_nothing(tmp_path):
    args = [
        "sweep",
        "--method",
        "identity",
        "--task",
        "D-R2R",
        "--seeds",
        "2",
        "--config",
        _tiny_config(tmp_path),
        "--out-dir",
        str(tmp_path),
    ]
    first = runner.invoke(app, args)
    assert first.exit_code == 0, first.output
    stored = _stored(tmp_path / "store")
    assert len(stored) == 2
    again = runner.invoke(app, args)
    assert again.exit_code == 0 and "0 run(s) done, 2 already stored" in again.output
    assert _stored(tmp_path / "store") == stored


def test_two_sweeps_in_two_processes_share_one_store(tmp_path):
    """Two OS processes sweep overlapping seeds (0-1 and 1-2) into one store at once: the store
    holds the union, one file per run, and the built file has each seed once."""
    common = [
        XDIO_BENCH,
        "sweep",
        "--method",
        "identity",
        "--task",
        "D-R2R",
        "--config",
        _tiny_config(tmp_path),
        "--store",
        str(tmp_path / "store"),
    ]
    procs = [
        subprocess.Popen(
            [*common, "--seed-start", start, "--seeds", "2", "--out-dir", str(tmp_path / f"o{start}")],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        for start in ("0", "1")
    ]
    outputs = [p.communicate(timeout=300)[0] for p in procs]
    assert [p.returncode for p in procs] == [0, 0], outputs
    assert sorted(_stored(tmp_path / "store")) == [
        f"runs/identity/D-R2R/{h}/seed-{s}.json"
        for h in [Path(next(iter(_stored(tmp_path / "store")))).parts[3]]
        for s in (0, 1, 2)
    ]
    report = collect(RunStore(tmp_path / "store"), tmp_path / "all")
    ((name, path),) = report.written.items()  # identity-bco<hash>: the tiny config's budgets
    assert name.startswith("identity-bco")
    assert [r["seed"] for r in json.loads(path.read_text())["runs"]] == [0, 1, 2]


def _units(seeds: list[int], method: str = "identity"):
    return grid([method], ["D-R2R"], seeds, Setting(), TINY)


def test_ray_with_two_workers_runs_a_grid_into_the_store(tmp_path):
    """A local Ray (2 CPUs) runs two units, one task each; the driver stores both; the runs
    are those the in-process executor produces (same per-episode returns)."""
    store = RunStore(tmp_path / "ray")
    seen: list[int] = []
    report = run_units(_units([0, 1]), store, workers=2, on_done=lambda u, o, e: seen.append(u.seed))
    assert report.ran == 2 and not report.errors and sorted(seen) == [0, 1]
    local = RunStore(tmp_path / "local")
    run_units(_units([1]), local)
    ray_run, local_run = store.get(_units([1])[0]).run, local.get(_units([1])[0]).run
    assert ray_run["inference"] == local_run["inference"]


@pytest.mark.slow
def test_ray_retries_a_run_whose_worker_is_killed(tmp_path, monkeypatch):
    """kill -9 of the worker process mid-run (the method's first fit SIGKILLs its own process):
    Ray retries the task on a new worker and the run completes and is stored."""
    marker = tmp_path / "killed"
    monkeypatch.setenv("XDIO_TEST_KILL_MARKER", str(marker))
    store = RunStore(tmp_path / "store")
    units = _units([0], method="kill_once:KillOnce")
    report = run_units(units, store, workers=1)
    assert marker.exists(), "the worker was never killed"
    assert report.ran == 1 and not report.errors, report.errors
    assert store.get(units[0]).run["status"] == "ok"


@pytest.mark.slow
def test_a_killed_driver_loses_no_finished_run_and_its_restart_duplicates_none(tmp_path):
    """kill -9 of a Ray sweep's driver once it has stored a run; the restart keeps every stored
    file byte for byte, runs only the rest, and the store ends with one file per run."""
    store = tmp_path / "store"
    args = [
        XDIO_BENCH,
        "sweep",
        "--method",
        "identity",
        "--task",
        "D-R2R",
        "--seeds",
        "4",
        "--config",
        _tiny_config(tmp_path),
        "--store",
        str(store),
        "--out-dir",
        str(tmp_path),
    ]
    driver = subprocess.Popen(
        [*args, "--workers", "1"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    deadline = time.time() + 240
    while not _stored(store) and time.time() < deadline and driver.poll() is None:
        time.sleep(0.2)
    os.kill(driver.pid, signal.SIGKILL)
    driver.wait()
    before = _stored(store)
    assert 1 <= len(before) < 4, f"{len(before)} runs stored before the kill"
    time.sleep(2)  # Ray's reaper ends the dead driver's local cluster
    restart = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert restart.returncode == 0, restart.stdout + restart.stderr
    assert f"{4 - len(before)} run(s) done, {len(before)} already stored" in restart.stdout
    after = _stored(store)
    assert len(after) == 4 and all(after[k] == v for k, v in before.items())
    (entry,) = tmp_path.glob("identity-bco*.json")  # the tiny config's budgets name the entry
    assert [r["seed"] for r in json.loads(entry.read_text())["runs"]] == [0, 1, 2, 3]
    try:  # Ray's agents of the dead driver's cluster outlive it in its session: end them
        os.killpg(driver.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def test_report_rebuilds_docs_results_md_byte_for_byte_from_the_shipped_entries():
    """docs/results.md is what the entries give (intro + generated tables + the dials +
    analysis), every entry validated as the board validates it."""
    from xdio_bench.experiments.report import checked_board, results_doc

    assert results_doc(checked_board(BOARD), ROOT / "docs") == (ROOT / "docs" / "results.md").read_text()


def test_report_puts_the_v1_tasks_in_their_own_tables_with_the_papers_v0_number_beside():
    """A v1 task's column reads the entry's v1 row (never its v0 one); the paper never ran v1,
    so its row under a method is labelled as the number of the v0 task of that name."""
    from xdio_bench.experiments.report import results_tables

    row = {
        "mean": 0.5,
        "std": 0.1,
        "n_seeds": 2,
        "success_rate": 0.25,
        "progress": 0.75,
        "iqm": 0.5,
        "iqm_ci_low": 0.4,
        "iqm_ci_high": 0.6,
        "map_error": None,
        "fit_seconds": 1.0,
    }
    entries = {"xdio": {"summary": {"xDIO/M-A2A-v1": row, "xDIO/M-A2A-v0": {**row, "mean": 0.01}}, "runs": []}}
    v1 = results_tables(entries).split("### v1 legged tasks")[1:]
    assert len(v1) == 3
    assert "| xdio | 0.500 ± 0.100 (n=2) | — |" in v1[0] and "| xdio (paper, on v0) | 0.78 | 1.00 |" in v1[0]
    assert "| xdio | 25% | — |" in v1[1] and "| xdio | 75% | — |" in v1[2]


def test_report_paired_compares_two_entries_seed_by_seed():
    result = runner.invoke(
        app, ["report", "paired", "xdio-named", "cyclegan-named", "--task", "M-R2R", "--board", str(BOARD)]
    )
    assert result.exit_code == 0, result.output
    assert (
        result.output
        == "M-R2R: xdio-named − cyclegan-named = +0.017 [-0.037, +0.059] (xdio-named better on 7/10 seeds)\n"
    )
    missing = runner.invoke(
        app,
        ["report", "paired", "xdio-named", "nope", "--task", "M-R2R", "--board", str(BOARD)],
        env={"COLUMNS": "300"},
    )
    assert missing.exit_code == 2 and "nope.json: no such leaderboard entry" in missing.output


def test_report_without_its_prose_files_is_a_user_error(tmp_path):
    result = runner.invoke(app, ["report", "--docs", str(tmp_path), "--board", str(BOARD)], env={"COLUMNS": "300"})
    assert result.exit_code == 2 and "results_intro.md: no such file" in result.output


@pytest.mark.slow
def test_report_command_writes_results_md_and_the_figures(tmp_path):
    """`xdio-bench report` (every entry validated) into a copy of docs/: the same results.md."""
    import shutil

    docs = tmp_path / "docs"
    docs.mkdir()
    for name in ("results_intro.md", "results_analysis.md"):
        shutil.copy(ROOT / "docs" / name, docs / name)
    result = runner.invoke(
        app, ["report", "--board", str(BOARD), "--docs", str(docs), "--readme", str(tmp_path / "README.md")]
    )
    assert result.exit_code == 0, result.output
    assert (docs / "results.md").read_bytes() == (ROOT / "docs" / "results.md").read_bytes()
    assert sorted(p.name for p in (docs / "figures").glob("*.png")) == [
        "score_vs_num_demos.png",
        "score_vs_num_proxy.png",
    ]


BAD_ARGS = {
    "neither suite nor method": (["sweep", "--task", "V-R2R"], "give --suite NAME"),
    "K out of range": (
        ["sweep", "--method", "cca", "--task", "M-R2R", "--num-demos", "500"],
        "num_demos 500: M-R2R's files hold 200",
    ),
    "K with a suite": (["sweep", "--suite", "smoke", "--num-demos", "5"], "come from the suite"),
    "seed start alone with a suite": (["sweep", "--suite", "smoke", "--seed-start", "3"], "needs --seeds"),
    "unknown method": (["sweep", "--suite", "smoke", "--method", "no_such_pkg:M"], "cannot import module"),
    "suite keeps no task": (["sweep", "--suite", "table2", "--task", "V-R2R"], "the grid is empty"),
    "negative seed start": (
        ["sweep", "--method", "identity", "--task", "D-R2R", "--seed-start", "-1"],
        "--seed-start: must be an integer >= 0, got -1",
    ),
    "negative alpha": (
        ["sweep", "--method", "identity", "--task", "D-R2R", "--alpha", "-1"],
        "--alpha: must be an integer >= 0, got -1",
    ),
    "no seeds": (
        ["sweep", "--method", "identity", "--task", "D-R2R", "--seeds", "0"],
        "--seeds: must be an integer >= 1",
    ),
}


@pytest.mark.parametrize("case", list(BAD_ARGS))
def test_bad_sweep_arguments_are_one_red_line_and_exit_2(tmp_path, case):
    args, message = BAD_ARGS[case]
    result = runner.invoke(app, [*args, "--out-dir", str(tmp_path)], env={"COLUMNS": "400"})
    assert result.exit_code == 2 and message in result.output and "Traceback" not in result.output, result.output
    assert not (tmp_path / "store").exists()


def test_an_unreadable_stored_run_is_named_in_one_line(tmp_path):
    store = tmp_path / "store"
    import_results([BOARD / "cca-k5-named.json"], RunStore(store))
    victim = next(store.glob("runs/cca/M-R2R/*/seed-4.json"))
    victim.write_text('{"format": "xdio-bench-run-v1", "key": ')  # a half-copied file
    result = runner.invoke(app, ["collect", str(store), "--out", str(tmp_path / "o")], env={"COLUMNS": "400"})
    assert result.exit_code == 2 and f"{victim}: not a readable stored run" in result.output, result.output
    assert "Traceback" not in result.output


@pytest.mark.parametrize("clash", ["other-configuration", "other-method-spec", "runs-the-store-lacks"])
def test_collect_never_overwrites_a_results_file_it_would_lose_runs_of(tmp_path, clash):
    """A results file of the same name but another configuration (an `eval` into results/ beside
    a sweep's entry), or holding runs the store lacks, is refused in one line and left as it was."""
    store, out = tmp_path / "store", tmp_path / "out"
    assert runner.invoke(app, ["store-import", str(BOARD / "cca-k5-named.json"), "--store", str(store)]).exit_code == 0
    out.mkdir()
    there = json.loads((BOARD / "cca-k5-named.json").read_text())
    if clash == "other-configuration":
        there["config"]["settings"]["num_demos"] = None  # `eval cca` at the protocol's K
        expected = "holds results of another method or configuration"
    elif clash == "other-method-spec":  # `eval my_pkg:CCA`, a class named cca too, at the same settings
        there["method_spec"] = "my_pkg:CCA"
        expected = "holds results of another method or configuration"
    else:
        extra = copy.deepcopy(there["runs"][0])
        extra["seed"] = 99
        there["runs"].append(extra)
        expected = "holds 1 run(s) the store lacks (xDIO/M-R2R-v0 seed 99"
    before = json.dumps(there)
    (out / "cca-k5-named.json").write_text(before)
    result = runner.invoke(
        app,
        ["collect", str(store), "--out", str(out), "--suite", "figures", "--protocol", "named"],
        env={"COLUMNS": "400"},
    )
    assert result.exit_code == 2 and expected in result.output, result.output
    assert (out / "cca-k5-named.json").read_text() == before


def test_an_entry_off_the_protocols_budgets_never_takes_the_methods_own_file_name():
    from xdio_bench.experiments.suites import entry_suffix

    anonymous = {"protocol": "anonymous"}
    assert entry_suffix({"num_demos": None, "overrides": {}, **anonymous}) == ""
    tiny = entry_suffix({"overrides": {"policy_steps": 500}, **anonymous})
    other = entry_suffix({"overrides": {"policy_steps": 600}, **anonymous})
    assert tiny.startswith("-bco") and other.startswith("-bco") and tiny != other
    assert entry_suffix({"num_demos": 5, "overrides": {"policy_steps": 500}, **anonymous}) == "-k5" + tiny
    # settings without a protocol are named ones (every file before protocol version 2)
    assert entry_suffix({"num_demos": 5, "overrides": {}}) == "-k5-named"


def test_a_sweeps_k_is_bounded_by_each_tasks_own_files():
    """M-A2A-v1's detour files hold 400 demos, every other file 200: K = 400 is a unit there and
    nowhere else, and an ad-hoc grid says which task refused it."""
    units = grid(["identity"], ["M-A2A-v1"], [0], Setting(num_demos=400))
    assert [(u.task, u.settings["num_demos"], u.entry) for u in units] == [("M-A2A-v1", 400, "identity-k400")]
    with pytest.raises(ValueError, match="num_demos 400: M-A2C-v1's files hold 200 demos a task"):
        grid(["identity"], ["M-A2A-v1", "M-A2C-v1"], [0], Setting(num_demos=400))


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_sweep_with_address_runs_on_a_running_cluster(tmp_path):
    """`ray start --head` (2 CPUs) as a cluster of its own, then `sweep --address HOST:PORT`:
    the runs are stored by the driver and score as the in-process executor's. The cluster is
    ended through its own process group (not `ray stop`, which ends every Ray on the machine)."""
    import tempfile

    ray_exe = str(Path(sys.executable).parent / "ray")
    port = _free_port()
    temp = tempfile.mkdtemp(prefix="xr", dir="/tmp")  # Ray's socket paths must stay short
    head = subprocess.Popen(
        [
            ray_exe,
            "start",
            "--head",
            "--block",
            "--num-cpus",
            "2",
            "--include-dashboard=false",
            "--port",
            str(port),
            "--temp-dir",
            temp,
            "--disable-usage-stats",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        store = tmp_path / "store"
        args = [
            XDIO_BENCH,
            "sweep",
            "--method",
            "identity",
            "--task",
            "D-R2R",
            "--seeds",
            "2",
            "--config",
            _tiny_config(tmp_path),
            "--store",
            str(store),
            "--out-dir",
            str(tmp_path / "out"),
        ]
        deadline, result = time.time() + 120, None
        while time.time() < deadline:  # the head takes a few seconds to accept drivers
            result = subprocess.run(
                [*args, "--address", f"127.0.0.1:{port}"], capture_output=True, text=True, timeout=300
            )
            if result.returncode == 0 or "no Ray cluster there" not in result.stdout + result.stderr:
                break
            time.sleep(2)
        assert result is not None and result.returncode == 0, result.stdout + result.stderr
        assert "2 run(s) done" in result.stdout
    finally:
        try:
            os.killpg(head.pid, signal.SIGTERM)
            head.wait(timeout=30)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            os.killpg(head.pid, signal.SIGKILL)
    on_cluster = RunStore(store)
    local = RunStore(tmp_path / "local")
    run_units(_units([0, 1]), local)
    for unit in _units([0, 1]):
        assert on_cluster.get(unit).run["inference"] == local.get(unit).run["inference"]
    assert list((store / "inverse" / "Reacher2").glob("seed-*.safetensors"))  # the workers shared it


def test_store_prune_removes_exactly_the_runs_a_landed_file_holds(tmp_path):
    """After landing, `store-prune FILE` removes the store's copies of the file's runs and nothing
    else; a run of the same key with other contents (a rerun elsewhere) is named, kept, exit 1;
    `--dry-run` removes nothing."""
    store = tmp_path / "store"
    import_results([BOARD / "cca-k5-named.json", BOARD / "cca-k20-named.json"], RunStore(store))
    before = _stored(store)  # k20's runs are another entry's (other settings): they stay
    held = _held_paths(store, BOARD / "cca-k5-named.json")
    victim = store / sorted(held)[0]
    record = json.loads(victim.read_text())
    record["run"]["fit_seconds"] += 1.0
    victim.write_text(json.dumps(record))

    result = runner.invoke(
        app,
        ["store-prune", str(BOARD / "cca-k5-named.json"), "--store", str(store), "--dry-run"],
        env={"COLUMNS": "400"},
    )
    assert result.exit_code == 1 and f"kept {victim}" in result.output and "9 run(s) would be removed" in result.output
    assert len(_stored(store)) == len(before)

    twice = [str(BOARD / "cca-k5-named.json")] * 2  # one key named by two files is removed once
    result = runner.invoke(app, ["store-prune", *twice, "--store", str(store)], env={"COLUMNS": "400"})
    assert result.exit_code == 1 and "9 run(s) removed, 1 kept apart" in result.output, result.output
    after = _stored(store)
    assert set(after) == (set(before) - held) | {str(victim.relative_to(store))}
    assert all(after[k] == before[k] for k in after if k != str(victim.relative_to(store)))
    assert all(any(d.iterdir()) for d in store.glob("runs/**/") if d.is_dir())  # no empty folders left


def _held_paths(store: Path, path: Path) -> set[str]:
    """Where in ``store`` a results file's runs are kept, relative to it."""
    from xdio_bench.experiments.store import _results_runs

    return {str(RunStore(store).path(unit).relative_to(store)) for unit, _, _ in _results_runs([path])}


@pytest.mark.parametrize("bad", ["truncated", "not-results", "missing"])
def test_store_prune_with_a_bad_results_file_removes_nothing(tmp_path, bad):
    store = tmp_path / "store"
    import_results([BOARD / "cca-k5-named.json"], RunStore(store))
    before = _stored(store)
    path = tmp_path / "bad.json"
    if bad == "truncated":
        path.write_text((BOARD / "cca-k5-named.json").read_text()[:500])
    elif bad == "not-results":
        path.write_text('{"runs": []}')
    result = runner.invoke(
        app, ["store-prune", str(BOARD / "cca-k5-named.json"), str(path), "--store", str(store)], env={"COLUMNS": "400"}
    )
    assert result.exit_code == 2 and "bad.json" in result.output and "Traceback" not in result.output, result.output
    assert len(result.output.strip().splitlines()) == 1
    assert _stored(store) == before
