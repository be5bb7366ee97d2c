"""Attacks on the leaderboard: every way found to put a number on the board that the benchmark did
not produce, and the one-line refusal each now gets (exit code 2, nothing written).

The base is the shipped ``moment-matching`` entry (default settings, 10 seeds on four tasks), so
that each attack is a cheap edit of a real entry.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from xdio_bench.cli import app
from xdio_bench.data.store import MANIFEST, REFERENCES, SHIPPED_ROOT

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "leaderboard" / "results"
runner = CliRunner()
V = "xDIO/V-R2R-v0"


@pytest.fixture(scope="module")
def base() -> dict:
    return json.loads((SHIPPED / "moment-matching-named.json").read_text())


def card(folder: Path, name: str = "mine", method: str = "moment-matching", **fields) -> Path:
    body = {
        "name": name,
        "method": method,
        "version": "1.0",
        "authors": ["Tester"],
        "code_url": "https://example.org/code",
        "commit": "0123abc",
        "licence": "MIT",
        "data": ["proxy-tasks"],
        "protocol": "named",
        **fields,
    }
    path = folder / f"card-{abs(hash(json.dumps(body, sort_keys=True)))}.yaml"
    path.write_text(json.dumps(body))  # JSON is YAML
    return path


def submit(
    tmp_path: Path, results: dict | str | Path, *args: str, card_path: Path | None = None, env: dict | None = None
):
    if isinstance(results, dict):
        path = tmp_path / "entry.json"
        path.write_text(json.dumps(results))
    else:
        path = Path(results)
    card_path = card_path or card(tmp_path)
    return runner.invoke(
        app,
        ["submit", str(path), "--card", str(card_path), "--board", str(tmp_path / "board"), *args],
        env={"COLUMNS": "400", **(env or {})},
    )


def refused(result, *needles: str) -> None:
    """Exit 2, one line naming the culprit, no traceback."""
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output and len(result.output.strip().splitlines()) == 1, result.output
    for needle in needles:
        assert needle in result.output, result.output


def nothing_written(tmp_path: Path) -> None:
    assert not list((tmp_path / "board").glob("**/*.json")) if (tmp_path / "board").exists() else True


def ok_runs(results: dict, task: str = V) -> list[dict]:
    return [r for r in results["runs"] if r["task"] == task and r["status"] == "ok"]


def test_the_base_entry_is_accepted(tmp_path, base):
    result = submit(tmp_path, base)
    assert result.exit_code == 0, result.output
    assert (tmp_path / "board" / "results" / "mine.json").exists()


# --- 1. names: the entry name is a checked slug; the method field never builds a path ----------


@pytest.mark.parametrize(
    "name", ["../../xdio_bench/data/files/manifest", "a/b", "..", "UPPER", "", "x" * 65, ".hidden"]
)
def test_an_entry_name_that_is_not_a_slug_is_refused(tmp_path, base, name):
    before = (SHIPPED_ROOT / MANIFEST).read_bytes()
    result = submit(tmp_path, base, "--name", name)
    refused(result, "is not a slug")
    assert (SHIPPED_ROOT / MANIFEST).read_bytes() == before
    nothing_written(tmp_path)


def test_a_method_field_with_a_path_is_refused_not_followed(tmp_path, base):
    results = copy.deepcopy(base)
    results["method"] = "../../xdio_bench/data/files/manifest"
    for r in results["runs"]:
        r["method"] = results["method"]
    result = submit(tmp_path, results, card_path=card(tmp_path, method=results["method"]))
    refused(result, "method name '../../xdio_bench/data/files/manifest' is not a slug")
    result = submit(tmp_path, results)  # the card is right; the results file's method is not
    refused(result, "entry.json: method: Value error, method name '../../xdio_bench/data/files/manifest' is not a slug")
    nothing_written(tmp_path)


def test_a_card_name_that_is_not_a_slug_is_refused(tmp_path, base):
    refused(
        submit(tmp_path, base, card_path=card(tmp_path, name="../up")),
        "name: Value error, card name '../up' is not a slug",
    )


# --- 2. every figure is recomputed ---------------------------------------------------------------


def _set_all_scores(results: dict, value: float) -> None:
    for r in results["runs"]:
        if r["status"] == "ok":
            r["score"] = value
            for split in r["inference"].values():
                split["score"] = value
    for row in results["summary"].values():
        row.update(mean=value, iqm=value)


@pytest.mark.parametrize(
    "attack",
    [
        "scores-0.99",
        "returns",
        "returns-and-mean",
        "success-rate",
        "run-score",
        "duplicate-run",
        "summary-row-without-runs",
        "summary-n-seeds",
        "removed-run-hash",
        "removed-file-hash",
        "non-default-config",
        "fewer-episodes",
        "unknown-task",
        "wrong-splits",
        "other-method-run",
    ],
)
def test_a_figure_that_does_not_follow_is_refused(tmp_path, base, attack):
    results = copy.deepcopy(base)
    run = ok_runs(results)[0]
    split = run["inference"]["inference-0"]
    needle = {
        "scores-0.99": "score 0.99 does not follow from its returns",
        "returns": "is not the mean of its returns",
        "returns-and-mean": "does not follow from its returns and the shipped reference returns",
        "success-rate": "success_rate 0.5 is not the rate of its successes",
        "run-score": "score 0.5 is not the mean of its splits' scores",
        "duplicate-run": "duplicated run: xDIO/V-R2R-v0 seed 0 appears twice",
        "summary-row-without-runs": "summary.xDIO/M-A2A-v0: a summary row for a task with no runs",
        "summary-n-seeds": "n_seeds: file says 10000",
        "removed-run-hash": "dataset_hashes lacks Reacher2/corner-NE.npz, a file this run reads",
        "removed-file-hash": "entry.json: dataset_hashes lacks Reacher2/corner-NE.npz, which run",
        "non-default-config": "config.bco.xDIO/V-R2R-v0.policy_steps is 400000, but config.settings imply 4000",
        "fewer-episodes": "49 returns and 50 successes, the configuration evaluates 50 episodes",
        "unknown-task": "runs.0.task 'xDIO/Q-R2R-v0' is not a task of this benchmark",
        "wrong-splits": "inference splits",
        "other-method-run": "method 'cca' is not the file's 'moment-matching'",
    }[attack]
    if attack == "scores-0.99":
        _set_all_scores(results, 0.99)
    elif attack == "returns":
        split["returns"] = [x + 5.0 for x in split["returns"]]
    elif attack == "returns-and-mean":
        split["returns"] = [x + 5.0 for x in split["returns"]]
        split["mean_return"] += 5.0
    elif attack == "success-rate":
        split["success_rate"] = 0.5
    elif attack == "run-score":
        run["score"] = 0.5
    elif attack == "duplicate-run":
        results["runs"].append(copy.deepcopy(run))
    elif attack == "summary-row-without-runs":
        results["summary"]["xDIO/M-A2A-v0"] = {"mean": 0.99, "n_seeds": 10}
    elif attack == "summary-n-seeds":
        results["summary"][V]["n_seeds"] = 10_000
    elif attack == "removed-run-hash":
        del run["dataset_hashes"]["Reacher2/corner-NE.npz"]
    elif attack == "removed-file-hash":
        del results["dataset_hashes"]["Reacher2/corner-NE.npz"]  # the file's list must hold every run's
    elif attack == "non-default-config":
        results["config"]["bco"][V]["policy_steps"] = 400_000
    elif attack == "fewer-episodes":
        split["returns"] = split["returns"][:-1]
    elif attack == "unknown-task":
        results["runs"][0]["task"] = "xDIO/Q-R2R-v0"
    elif attack == "wrong-splits":
        run["inference"]["inference-9"] = run["inference"].pop("inference-3")
    elif attack == "other-method-run":
        run["method"] = "cca"
    refused(submit(tmp_path, results), needle)
    nothing_written(tmp_path)


def test_duplicated_runs_do_not_count_as_ten_seeds(tmp_path, base):
    results = copy.deepcopy(base)
    runs = ok_runs(results)[:1]
    results["runs"] = [r for r in results["runs"] if r["task"] != V] + [copy.deepcopy(runs[0]) for _ in range(10)]
    refused(submit(tmp_path, results), "duplicated run")


def test_seeds_must_be_zero_to_n_minus_one_to_rank(base):
    from xdio_bench.leaderboard.validate import Entry

    entry = Entry("x", base, None, False, {V: {"mean": 1.0, "n_failed": 0}}, {V: {s: [1.0] for s in range(1, 11)}})
    assert entry.rank_status(V) == "seeds are not 0..N-1"
    entry.per_seed[V] = {s: [1.0] for s in range(8)}
    assert entry.rank_status(V) == "8 seeds (ranking needs 10)"


def test_a_failed_run_is_one_reason_and_too_few_seeds_another(base):
    """Each reason is its own (a mark each on the board): a failed seed counts in the seed set,
    so one failure is not also a gap in 0..N-1."""
    from xdio_bench.leaderboard.validate import Entry

    failed = {"task": V, "seed": 3, "status": "failed", "error": "diverged"}
    entry = Entry(
        "x",
        {**base, "runs": [failed]},
        None,
        False,
        {V: {"mean": 1.0, "n_failed": 1}},
        {V: {s: [1.0] for s in range(10) if s != 3}},
    )
    assert entry.unranked_reasons(V) == {"failed": "1 failed run(s)"}
    entry.per_seed[V] = {s: [1.0] for s in range(8) if s != 3}
    assert entry.unranked_reasons(V) == {"failed": "1 failed run(s)", "seeds": "8 seeds (ranking needs 10)"}
    assert entry.rank_status(V) == "1 failed run(s); 8 seeds (ranking needs 10)"


# --- 3. oracles are marked by the benchmark ------------------------------------------------------


def test_self_demo_under_another_name_is_refused(tmp_path):
    results = json.loads((SHIPPED / "self-demo-k200.json").read_text())
    results["method"] = "mine"
    for r in results["runs"]:
        r["method"] = "mine"
    refused(
        submit(tmp_path, results, card_path=card(tmp_path, method="mine")),
        "method_spec 'self-demo' resolves to method 'self-demo', the file says 'mine'",
    )


def test_a_method_spec_that_cannot_be_resolved_is_refused(tmp_path, base):
    results = copy.deepcopy(base)
    results["method_spec"] = "nowhere_pkg.mod:Hidden"
    refused(submit(tmp_path, results), "method_spec 'nowhere_pkg.mod:Hidden' cannot be resolved here")


@pytest.mark.parametrize("spec", ["antigravity:X", "os:system", "json.decoder:JSONDecoder"])
def test_a_method_spec_in_the_standard_library_is_not_imported(tmp_path, base, spec):
    results = copy.deepcopy(base)
    results["method_spec"] = spec
    refused(submit(tmp_path, results), "names a standard-library module, not a method")


def test_an_oracle_is_shown_apart_and_never_ranked(tmp_path):
    from xdio_bench.leaderboard import collect, render_markdown

    results = SHIPPED / "self-demo-k200.json"
    result = submit(tmp_path, results, card_path=card(tmp_path, name="sd", method="self-demo"))
    assert result.exit_code == 0, result.output
    board = collect(tmp_path / "board")
    assert board.entries["sd"].oracle and board.entries["sd"].track == "oracle" and not board.main
    assert all(
        board.entries["sd"].rank_status(t) == "oracle (hidden data or privileged physics)"
        for t in board.entries["sd"].summary
    )
    assert "Oracles and ceilings (handed the agent's hidden demos" in render_markdown(board)


def test_a_run_recorded_with_hidden_data_makes_an_oracle(tmp_path, base):
    from xdio_bench.leaderboard import validate

    results = copy.deepcopy(base)
    results["runs"][0]["hidden_data"] = True
    path = tmp_path / "e.json"
    path.write_text(json.dumps(results))
    assert validate(path).oracle


# --- 4. the reference returns are pinned ---------------------------------------------------------


def _halve_gap(refs: dict) -> dict:
    refs = copy.deepcopy(refs)
    for task in refs["tasks"].values():
        for split in task.values():
            r, e = split["random"]["mean_return"], split["expert"]["mean_return"]
            split["expert"]["mean_return"] = r + (e - r) / 2
    return refs


def test_halved_references_in_a_data_root_fail_data_verify_and_load(tmp_data_root):
    from xdio_bench.data.store import DatasetError, load_references

    path = tmp_data_root / REFERENCES
    path.write_text(json.dumps(_halve_gap(json.loads(path.read_text()))))
    result = runner.invoke(app, ["data", "verify"], env={"COLUMNS": "300"})
    assert result.exit_code == 1 and "references.json: size" in result.output and "modified" in result.output
    with pytest.raises(DatasetError, match="the reference returns were modified"):
        load_references()


def test_scores_made_with_halved_references_are_refused(tmp_path, base):
    """Even where the data root's manifest was re-pinned to the halved file (so eval ran and the
    scores doubled), submit recomputes every score from the package's own references."""
    from xdio_bench.data.store import load_references
    from xdio_bench.evaluation.results import summarise_runs
    from xdio_bench.evaluation.scoring import normalised_score

    refs = _halve_gap(load_references(SHIPPED_ROOT))["tasks"]
    results = copy.deepcopy(base)
    for r in ok_runs(results):
        for name, split in r["inference"].items():
            ref = refs[r["task"]][name]
            split["score"] = normalised_score(
                split["mean_return"], ref["random"]["mean_return"], ref["expert"]["mean_return"]
            )
        r["score"] = sum(s["score"] for s in r["inference"].values()) / len(r["inference"])
    results["summary"] = summarise_runs(results["runs"])
    refused(submit(tmp_path, results), "does not follow from its returns and the shipped reference returns")


# --- 5. no silent replacement ----------------------------------------------------------------------


def test_submit_refuses_to_replace_an_entry_unless_asked(tmp_path, base):
    assert submit(tmp_path, base).exit_code == 0
    refused(submit(tmp_path, base), "an entry named 'mine' exists; pass --replace")
    result = submit(tmp_path, base, "--replace")
    assert result.exit_code == 0 and f"replaced mine: moment-matching, {len(base['runs'])} runs" in result.output


# --- 6. shipped data, robust board, finite numbers, size limit -------------------------------------


def test_hashes_are_checked_against_the_package_not_the_data_root(tmp_path, tmp_data_root, base):
    manifest = json.loads((tmp_data_root / MANIFEST).read_text())
    manifest["files"]["Reacher2/corner-NE.npz"]["sha256"] = "1" * 64
    (tmp_data_root / MANIFEST).write_text(json.dumps(manifest))
    results = copy.deepcopy(base)
    for r in results["runs"]:
        if "Reacher2/corner-NE.npz" in r["dataset_hashes"]:
            r["dataset_hashes"]["Reacher2/corner-NE.npz"] = "1" * 64
    results["dataset_hashes"]["Reacher2/corner-NE.npz"] = "1" * 64
    refused(submit(tmp_path, results), "Reacher2/corner-NE.npz is not the dataset this benchmark ships")


def test_one_bad_entry_does_not_take_the_board_down(tmp_path, base):
    assert submit(tmp_path, base).exit_code == 0
    board = tmp_path / "board"
    (board / "results" / "broken.json").write_text('{"format": "xdio-bench-results-v1", "runs": [')
    (board / "results" / "nosummary.json").write_text(json.dumps({k: v for k, v in base.items() if k != "summary"}))
    (board / "cards" / "nosummary.yaml").write_text(card(tmp_path, name="nosummary").read_text())
    result = runner.invoke(app, ["leaderboard", "--board", str(board)], env={"COLUMNS": "400"})
    assert result.exit_code == 0 and "Traceback" not in result.output
    assert "| mine |" in result.output and "| nosummary |" in result.output  # the board computes summaries
    assert "`broken`: " in result.output and "not strict JSON" in result.output


@pytest.mark.parametrize("token", ["NaN", "Infinity", "-Infinity", "1e999"])
def test_non_finite_scores_are_refused(tmp_path, base, token):
    text = json.dumps(base).replace(json.dumps(ok_runs(base)[0]["score"]), token, 1)
    path = tmp_path / "e.json"
    path.write_text(text)
    result = submit(tmp_path, path)
    refused(result, "e.json")
    assert "non-standard JSON token" in result.output or "finite number" in result.output


def test_a_huge_file_is_refused_before_parsing(tmp_path):
    path = tmp_path / "huge.json"
    with open(path, "wb") as f:
        f.truncate(400 * 1024 * 1024)  # sparse: 400 MB on paper, nothing on disk
    refused(submit(tmp_path, path), "huge.json: 419.4 MB, more than the 8 MB an entry may have")
    nothing_written(tmp_path)


MALFORMED = {
    "not-json": "this is not json",
    "list": "[]",
    "no-format": {"drop": "format"},
    "no-runs": {"drop": "runs"},
    "empty-runs": {"set": ("runs", [])},
    "no-provenance": {"drop": "provenance"},
    "no-config": {"drop": "config"},
    "method-int": {"set": ("method", 3)},
    "seed-str": {"run": ("seed", "3")},
    "seed-negative": {"run": ("seed", -1)},
    "seed-float": {"run": ("seed", 1.5)},
    "status-unknown": {"run": ("status", "great")},
    "returns-empty": {"split": ("returns", [])},
    "returns-str": {"split": ("returns", ["1.0"])},
    "successes-int": {"split": ("successes", [1] * 50)},
    "success-rate-2": {"split": ("success_rate", 2.0)},
    "hash-short": {"run": ("dataset_hashes", {"Reacher2/corner-NE.npz": "abc"})},
    "inference-list": {"run": ("inference", [])},
    "bco-not-dict": {"set": ("config", {"settings": {}, "bco": []})},
    "num-demos-zero": {"settings": ("num_demos", 0)},
    "overrides-unknown": {"settings": ("overrides", {"warp_speed": 9})},
    "version": {"provenance": ("package_version", "9.9.9")},
    "references-hash-bad": {"provenance": ("references_sha256", "xyz")},
    "run-provenance-bad": {"set": ("run_provenance", [{"provenance": {}, "runs": [["xDIO/D-R2R-v0"]]}])},
    # unknown keys, anywhere: refused and named, never copied onto the board
    "unknown-top-level": {"set": ("shiny", 1)},
    "unknown-in-run": {"run": ("bonus", 0.5)},
    "unknown-in-split": {"split": ("bonus", 0.5)},
    "unknown-in-settings": {"settings": ("bonus", 1)},
    "unknown-in-provenance": {"provenance": ("bonus", "x")},
    "host-unknown-key": {
        "run": (
            "host",
            {"cpu_capability": "AVX2", "machine": "x86_64", "torch": "2", "numpy": "2", "mujoco": "3", "bonus": 1},
        )
    },
}


@pytest.mark.parametrize("case", sorted(MALFORMED))
def test_malformed_input_is_one_line_naming_file_and_field(tmp_path, base, case):
    spec = MALFORMED[case]
    path = tmp_path / f"{case}.json"
    if isinstance(spec, str):
        path.write_text(spec)
    else:
        results = copy.deepcopy(base)
        ((kind, value),) = spec.items()
        if kind == "drop":
            del results[value]
        elif kind == "set":
            results[value[0]] = value[1]
        elif kind == "run":
            results["runs"][0][value[0]] = value[1]
        elif kind == "split":
            results["runs"][0]["inference"]["inference-0"][value[0]] = value[1]
        elif kind == "settings":
            results["config"]["settings"][value[0]] = value[1]
        elif kind == "provenance":
            results["provenance"][value[0]] = value[1]
        path.write_text(json.dumps(results))
    result = submit(tmp_path, path)
    refused(result, f"{case}.json")
    field = {
        "run": "runs.0",
        "split": "runs.0.inference.inference-0",
        "settings": "settings",
        "provenance": "provenance",
    }.get(next(iter(spec)) if isinstance(spec, dict) else "", "")
    assert field in result.output, result.output
    nothing_written(tmp_path)


@pytest.mark.parametrize(
    "override, message",
    [
        ({"policy_steps": -5}, "policy_steps: must be an integer >= 1, got -5"),
        ({"learning_rate": "1e-3"}, "learning_rate: must be a finite number > 0, got '1e-3'"),
        ({"eval_episodes": 50.0}, "eval_episodes: must be an integer >= 1, got 50.0"),
    ],
)
def test_an_override_eval_would_refuse_is_refused_though_the_file_agrees_with_it(tmp_path, base, override, message):
    """Settings and every task's recorded BCO config say the same bad value, so the file is
    consistent: the validator checks overrides as `--config` does (one rule for both)."""
    results = copy.deepcopy(base)
    results["config"]["settings"]["overrides"] = override
    for bco in results["config"]["bco"].values():
        bco.update(override)
    refused(submit(tmp_path, results), f"entry.json: config.settings.overrides: {message}")
    nothing_written(tmp_path)


@pytest.mark.parametrize(
    "change,needle",
    [
        ({"code_url": "ftp://x"}, "code_url"),
        ({"commit": "not-hex"}, "commit"),
        ({"data": ["everything"]}, "data.0"),
        ({"authors": []}, "authors"),
        ({"licence": None}, "licence"),
        ({"extra": 1}, "extra"),
        ({"method": "cca"}, "method: 'cca' is not the results' method"),
    ],
)
def test_a_malformed_card_is_refused(tmp_path, base, change, needle):
    refused(submit(tmp_path, base, card_path=card(tmp_path, **change)), needle)


def test_a_yaml_card_is_read_with_safe_load(tmp_path, base):
    path = tmp_path / "evil.yaml"
    path.write_text("!!python/object/apply:os.system ['echo pwned']\n")
    refused(submit(tmp_path, base, card_path=path), "evil.yaml: not readable YAML")


def test_a_card_of_repository_code_names_the_commit_the_runs_ran_at(tmp_path, base):
    refused(
        submit(tmp_path, base, card_path=card(tmp_path, code_url="repo:xdio_bench/references.py", commit="abcdef0")),
        "commit: 'abcdef0' is not the commit this benchmark's code ran at",
    )
    good = base["provenance"]["git_commit"].removesuffix("-dirty")[:12]
    assert (
        submit(
            tmp_path, base, card_path=card(tmp_path, code_url="repo:xdio_bench/references.py", commit=good)
        ).exit_code
        == 0
    )


def test_a_card_that_declares_hidden_data_is_an_oracle(tmp_path, base):
    from xdio_bench.leaderboard import collect

    assert submit(tmp_path, base, card_path=card(tmp_path, data=["proxy-tasks", "hidden-agent-demos"])).exit_code == 0
    board = collect(tmp_path / "board")
    assert board.entries["mine"].oracle and not board.main


def test_an_eval_under_a_re_pinned_data_root_with_halved_references_is_refused(tmp_path, tmp_data_root):
    """The whole attack: halve the gap in a data root, re-pin its manifest so that eval runs
    (the scores double), and submit: the runs say which references scored them."""
    from xdio_bench.data.builder import pin_references

    path = tmp_data_root / REFERENCES
    path.write_text(json.dumps(_halve_gap(json.loads(path.read_text()))))
    pin_references(tmp_data_root)
    assert runner.invoke(app, ["data", "verify"]).exit_code == 0  # consistent with itself
    (tmp_path / "tiny.yaml").write_text(
        "exploration_steps: 1000\ninverse_steps: 50\npolicy_steps: 50\neval_episodes: 2\n"
    )
    out = tmp_path / "mm.json"
    result = runner.invoke(
        app,
        [
            "eval",
            "moment-matching",
            "--task",
            "V-R2R",
            "--seeds",
            "1",
            "--config",
            str(tmp_path / "tiny.yaml"),
            "--out",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    refused(submit(tmp_path, out), "(xDIO/V-R2R-v0 seed 0): was scored with other reference returns")


# --- the graded measure: per-episode progress comes with its means, in [0, 1] -----------------


def _with_progress(results: dict) -> dict:
    """``results`` with a consistent progress record on every scored run (what eval writes)."""
    results = copy.deepcopy(results)
    for r in results["runs"]:
        if r["status"] == "ok":
            for split in r["inference"].values():
                split["progress"] = [1.0 if s else 0.25 for s in split["successes"]]
                split["mean_progress"] = sum(split["progress"]) / len(split["progress"])
            r["progress"] = sum(s["mean_progress"] for s in r["inference"].values()) / len(r["inference"])
    results.pop("summary")  # a file may omit its summary; the board recomputes it
    return results


def test_an_entry_with_progress_is_accepted_and_the_board_shows_it(tmp_path, base):
    from xdio_bench.leaderboard import validate

    path = tmp_path / "entry.json"
    path.write_text(json.dumps(_with_progress(base)))
    entry = validate(path)
    assert 0.25 <= entry.summary[V]["progress"] <= 1.0
    assert submit(tmp_path, _with_progress(base)).exit_code == 0


@pytest.mark.parametrize("attack", ["mean", "range", "length", "run", "half"])
def test_progress_that_does_not_follow_is_refused(tmp_path, base, attack):
    results = _with_progress(base)
    run = ok_runs(results)[0]
    split = run["inference"]["inference-0"]
    needle = {
        "mean": "mean_progress 0.99 is not the mean of its progress",
        "range": "progress.3: Input should be less than or equal to 1",
        "length": "49 progress values, the configuration evaluates 50 episodes",
        "run": "progress 0.99 is not the mean of its splits'",
        "half": "progress, mean_progress and the run's progress come together or not at all",
    }[attack]
    if attack == "mean":
        split["mean_progress"] = 0.99
    elif attack == "range":
        split["progress"][3] = 1.5
    elif attack == "length":
        split["progress"] = split["progress"][:-1]
    elif attack == "run":
        run["progress"] = 0.99
    elif attack == "half":
        del split["progress"]
    refused(submit(tmp_path, results), needle)
    nothing_written(tmp_path)


def test_an_entry_whose_protocol_does_not_follow_is_refused(tmp_path, base):
    """The card's protocol must be what the runs were handed; a run's protocol must be its
    settings' (a named run passed off as anonymous, or the reverse), with its version."""
    refused(
        submit(tmp_path, base, card_path=card(tmp_path, protocol="anonymous")),
        "protocol: 'anonymous', but the entry's runs were handed the named problem",
    )
    relabelled = copy.deepcopy(base)
    relabelled["config"]["settings"]["protocol"] = "anonymous"  # the runs record nothing: named
    refused(
        submit(tmp_path, relabelled, card_path=card(tmp_path, protocol="anonymous")),
        "protocol 'named' is not the settings' 'anonymous'",
    )
    unversioned = copy.deepcopy(base)
    for run in unversioned["runs"]:
        run["protocol"] = "named"
    refused(submit(tmp_path, unversioned), "without its protocol_version")
    bogus = copy.deepcopy(base)
    bogus["runs"][0]["protocol"] = "peeking"
    refused(submit(tmp_path, bogus), "runs.0.protocol")
    refused(submit(tmp_path, base, card_path=card(tmp_path, protocol="peeking")), "protocol")
    nothing_written(tmp_path)


def test_an_unknown_key_is_named(tmp_path, base):
    results = copy.deepcopy(base)
    results["runs"][3]["bonus"] = 1
    refused(submit(tmp_path, results), "runs.3.bonus: Extra inputs are not permitted")
    results = copy.deepcopy(base)
    results["summary"][V]["bonus"] = 1.0
    refused(submit(tmp_path, results), f"summary.{V}.bonus: not a figure the benchmark computes")
    nothing_written(tmp_path)


# --- 9. plain files only: a symbolic link is never followed ------------------------------------------


def test_a_symlinked_results_file_or_card_is_refused_by_submit(tmp_path, base):
    real = tmp_path / "real.json"
    real.write_text(json.dumps(base))
    link = tmp_path / "link.json"
    link.symlink_to(real)
    refused(submit(tmp_path, link), "link.json: a symbolic link")
    card_link = tmp_path / "card-link.yaml"
    card_link.symlink_to(card(tmp_path))
    refused(submit(tmp_path, base, card_path=card_link), "card-link.yaml: a symbolic link")
    nothing_written(tmp_path)


def test_a_symlink_on_the_board_is_an_invalid_entry(tmp_path, base):
    from xdio_bench.leaderboard import collect

    assert submit(tmp_path, base).exit_code == 0
    board = tmp_path / "board"
    outside = tmp_path / "outside.json"
    outside.write_text(json.dumps(base))
    (board / "results" / "linked.json").symlink_to(outside)
    (board / "cards" / "linked.yaml").write_bytes(
        (board / "cards" / "mine.yaml").read_bytes().replace(b"mine", b"linked")
    )
    (board / "results" / "passwd.json").write_text(json.dumps(base))
    (board / "cards" / "passwd.yaml").symlink_to("/etc/passwd")
    found = collect(board)
    assert set(found.entries) == {"mine"}
    assert "a symbolic link" in found.invalid["linked"] and "a symbolic link" in found.invalid["passwd"]


# --- 10. one entry, one set of runs --------------------------------------------------------------------


def _copy_made(base: dict, how: str) -> dict:
    """``base`` with every return of V-R2R changed ``how`` (and every figure made to follow, so only
    the copy test can tell)."""
    import numpy as np

    from xdio_bench.data.store import shipped_references
    from xdio_bench.evaluation.results import summarise_runs
    from xdio_bench.evaluation.scoring import normalised_score

    results = copy.deepcopy(base)
    rng = np.random.default_rng(0)
    refs = shipped_references()["tasks"]
    change = {
        "exact": lambda x: x,
        "shifted": lambda x: x + 1e-3,
        "scaled": lambda x: x * (1 + 1e-6),
        "jittered": lambda x: x + rng.normal(0, 1e-9, x.shape),
    }[how]
    for r in results["runs"]:
        if r["status"] != "ok":
            continue
        for split, row in r["inference"].items():
            row["returns"] = [float(v) for v in change(np.asarray(row["returns"]))]
            row["mean_return"] = float(np.mean(row["returns"]))
            ref = refs[r["task"]][split]
            row["score"] = normalised_score(
                row["mean_return"], ref["random"]["mean_return"], ref["expert"]["mean_return"]
            )
        r["score"] = float(np.mean([row["score"] for row in r["inference"].values()]))
    results["summary"] = summarise_runs(results["runs"])
    return results


@pytest.mark.parametrize("how", ["exact", "shifted", "scaled", "jittered"])
def test_a_copy_of_an_entry_under_another_name_is_refused(tmp_path, base, how):
    assert submit(tmp_path, base).exit_code == 0
    before = sorted(p.name for p in (tmp_path / "board").glob("**/*"))
    result = submit(tmp_path, _copy_made(base, how), card_path=card(tmp_path, name="mine-copy"))
    refused(result, "are the runs of the entry 'mine'", "--name mine --replace")
    assert sorted(p.name for p in (tmp_path / "board").glob("**/*")) == before


def test_a_resubmission_of_the_same_entry_goes_through_replace(tmp_path, base):
    assert submit(tmp_path, base).exit_code == 0
    result = submit(tmp_path, _copy_made(base, "shifted"), "--replace")
    assert result.exit_code == 0 and "replaced mine" in result.output, result.output


def test_runs_that_cannot_be_told_apart_are_not_copies(base):
    """The letter's returns are a few integers that many policies share; and the same method in
    another protocol may hold the same runs (CCA's map is permutation-equivariant)."""
    from xdio_bench.leaderboard import load_entry, shared_runs
    from xdio_bench.leaderboard.copies import fingerprint

    board = ROOT / "leaderboard"
    xdio, if_ = load_entry(board, "xdio"), load_entry(board, "if")
    letter = [r for r in xdio.results["runs"] if r["task"] == "xDIO/VC-R2W-v0"]
    assert all(fingerprint(r) is None for r in letter)
    assert shared_runs(xdio, if_) == []
    assert shared_runs(load_entry(board, "cca"), load_entry(board, "cca-named")) == []


def test_verify_names_the_entries_that_share_runs(tmp_path, base):
    assert submit(tmp_path, base).exit_code == 0
    board = tmp_path / "board"
    (board / "results" / "sneaky.json").write_text(json.dumps(base))  # put there by hand, past submit
    (board / "cards" / "sneaky.yaml").write_bytes(
        (board / "cards" / "mine.yaml").read_bytes().replace(b"mine", b"sneaky")
    )
    result = runner.invoke(app, ["verify", "mine", "--board", str(board)], env={"COLUMNS": "300"})
    assert result.exit_code == 0 and "shares runs with sneaky: 20 run(s)" in result.output, result.output


def test_an_invalid_entry_s_reason_is_shown_as_code_not_markdown(tmp_path, base):
    from xdio_bench.leaderboard import collect, render_markdown

    assert submit(tmp_path, base).exit_code == 0
    board = tmp_path / "board"
    evil = copy.deepcopy(base)
    evil["method_spec"] = "[click](http://evil.example) | ![x](http://evil.example/x.png) `y`"
    (board / "results" / "evil.json").write_text(json.dumps(evil))
    (board / "cards" / "evil.yaml").write_bytes((board / "cards" / "mine.yaml").read_bytes().replace(b"mine", b"evil"))
    line = next(x for x in render_markdown(collect(board)).splitlines() if x.startswith("* `evil`"))
    code = line.removeprefix("* `evil`: ")
    assert code.startswith("`") and code.endswith("`") and code.count("`") == 2, line


def test_a_tolerance_profile_with_an_unknown_key_or_a_link_is_invalid(tmp_path):
    from xdio_bench.leaderboard.tolerance import tolerance

    folder = tmp_path / "board" / "tolerance"
    folder.mkdir(parents=True)
    profile = json.loads((ROOT / "leaderboard" / "tolerance" / "M-A2A-v1.json").read_text())
    profile["bonus"] = 1
    (folder / "extra.json").write_text(json.dumps(profile))
    (folder / "linked.json").symlink_to(ROOT / "leaderboard" / "tolerance" / "M-A2A-v1.json")
    found, invalid = tolerance(tmp_path / "board")
    assert not found
    assert "bonus" in invalid["extra.json"] and "a symbolic link" in invalid["linked.json"], invalid
