"""Re-run verification of a shipped entry: one cheap run (moment-matching on V-R2W, ~20 s)."""

from __future__ import annotations

import copy
import json
import re
import shutil
from pathlib import Path

import numpy as np
from typer.testing import CliRunner

from xdio_bench.cli import app
from xdio_bench.data.store import shipped_references
from xdio_bench.evaluation.results import summarise_runs
from xdio_bench.evaluation.scoring import normalised_score

ROOT = Path(__file__).resolve().parents[1] / "leaderboard"
runner = CliRunner()


def test_sampling_is_seeded_and_printed():
    from xdio_bench.leaderboard import load_entry
    from xdio_bench.leaderboard.rerun import sample_runs

    entry = load_entry(ROOT, "moment-matching-named")
    assert sample_runs(entry, 3, seed=7) == sample_runs(entry, 3, seed=7)
    assert sample_runs(entry, 3, seed=7) != sample_runs(entry, 3, seed=8)
    assert all(t == "xDIO/V-R2W-v0" for t, _ in sample_runs(entry, 4, task="V-R2W"))
    legs = load_entry(ROOT, "ground-truth")  # a task's key names one version: M-A2A is v0, M-A2A-v1 v1
    assert {t for t, _ in sample_runs(legs, 20, task="M-A2A")} == {"xDIO/M-A2A-v0"}
    assert {t for t, _ in sample_runs(legs, 20, task="M-A2A-v1")} == {"xDIO/M-A2A-v1"}
    assert {t for t, _ in sample_runs(legs, 20, task="xDIO/M-A2A-v1")} == {"xDIO/M-A2A-v1"}


def test_a_rerun_reproduces_the_returns_and_catches_consistently_shifted_ones(tmp_path):
    """An entry whose V-R2W returns were shifted by 0.5 with every figure made to follow (so it
    passes validation) is caught by re-running: the rerun gives the true returns back, which
    differ from the entry's by exactly the shift.

    The true returns are this machine's: torch's float kernels differ between CPU kinds (the
    shipped V-R2W-v0 seed 8 reruns 1.0 apart in one episode's return on an AVX2-only host), so
    the sampled run's returns are first recomputed here, then shifted."""
    from xdio_bench.leaderboard import load_entry
    from xdio_bench.leaderboard.rerun import run_again, sample_runs

    shipped = load_entry(ROOT, "moment-matching-named")
    results = shipped.results
    ((task, seed),) = sample_runs(shipped, 1, seed=0, task="V-R2W")
    here = run_again(shipped, task, seed)
    tampered = copy.deepcopy(results)
    refs = shipped_references()["tasks"]["xDIO/V-R2W-v0"]["write-C"]
    for r in tampered["runs"]:
        if r["task"] == "xDIO/V-R2W-v0":
            split = r["inference"]["write-C"]
            true = here.inference["write-C"]["returns"] if r["seed"] == seed else split["returns"]
            split["returns"] = [x + 0.5 for x in true]
            split["mean_return"] = float(np.mean(split["returns"]))
            split["score"] = normalised_score(
                split["mean_return"], refs["random"]["mean_return"], refs["expert"]["mean_return"]
            )
            r["score"] = split["score"]
    tampered["summary"] = summarise_runs(tampered["runs"])
    for r in tampered["runs"]:
        if (r["task"], r["seed"]) == (task, seed):
            r["host"] = here.host  # recorded on a host of this one's kind: only bit for bit will do
    board = tmp_path / "board"
    (board / "results").mkdir(parents=True)
    (board / "cards").mkdir()
    (board / "results" / "moment-matching-named.json").write_text(json.dumps(tampered))
    shutil.copy(ROOT / "cards" / "moment-matching-named.yaml", board / "cards")
    result = runner.invoke(app, ["verify", "moment-matching-named", "--board", str(board)], env={"COLUMNS": "300"})
    assert (
        result.exit_code == 0 and f"valid ({len(tampered['runs'])} runs" in result.output
    )  # validation alone cannot tell
    result = runner.invoke(
        app,
        ["verify", "moment-matching-named", "--board", str(board), "--rerun", "1", "--task", "V-R2W"],
        env={"COLUMNS": "300"},
    )
    assert result.exit_code == 1, result.output
    from xdio_bench.seeding import host_label

    assert f"drawn with --sample-seed 0 on a {host_label(here.host)} host: V-R2W-v0 seed" in result.output
    assert re.search(r"differs max \|Δ return\| 0\.5 \(score recorded", result.output), result.output
    assert "a host of the run's own kind reproduces it bit for bit" in result.output
    assert "0/1 re-runs agree" in result.output


def _outcome(z: dict[str, float], recorded: dict | None, diff: float = 0.3, error: str | None = None):
    from xdio_bench.leaderboard.rerun import RerunOutcome
    from xdio_bench.seeding import host

    return RerunOutcome("xDIO/V-R2R-v0", 0, diff, 0.9, 0.91, 1.0, error, recorded, host(), z)


def test_the_verdicts_of_a_rerun():
    """Bit for bit; within noise only on a host of another (or an unrecorded) kind and within
    the Bonferroni bound; differs otherwise (own kind, far off, no spread, failed)."""
    from xdio_bench.leaderboard.rerun import DIFFERS, NOISE, SAME, judge, z_threshold
    from xdio_bench.seeding import host

    here, other = host(), {**host(), "cpu_capability": "AVX2", "blas": "openblas 0.3.30 Haswell"}
    vendor = "AuthenticAMD" if here["cpu_vendor"] == "GenuineIntel" else "GenuineIntel"
    other_vendor = {**here, "cpu_vendor": vendor}  # one capability, another maker: MKL differs
    no_vendor = {k: v for k, v in here.items() if k not in ("cpu_vendor", "cpu_model")}  # recorded before they were
    limit = z_threshold(8 * 2)  # the eight outcomes below, two splits each
    assert 3.5 < limit < 3.7  # 0.005 over 16 comparisons, two-sided
    cases = [
        (_outcome({"a": 0.1, "b": 0.2}, here, diff=0.0), SAME),
        (_outcome({"a": 0.1, "b": 0.2}, here), DIFFERS),  # own kind: must be exact
        (_outcome({"a": 0.1, "b": limit - 0.01}, other), NOISE),
        (_outcome({"a": 0.1, "b": 1.0}, None), NOISE),  # kind not recorded
        (_outcome({"a": 0.1, "b": 1.0}, other_vendor), NOISE),
        (_outcome({"a": 0.1, "b": 1.0}, no_vendor), NOISE),  # its kind not known whole
        (_outcome({"a": 0.1, "b": limit + 0.01}, other), DIFFERS),  # beyond the seed-to-seed spread
        (_outcome({"a": float("nan"), "b": 0.0}, other), DIFFERS),
    ]  # nothing to judge by
    outcomes = judge([o for o, _ in cases])
    assert [o.verdict for o in outcomes] == [v for _, v in cases], [(o.verdict, o.why) for o in outcomes]
    assert outcomes[4].why.startswith(f"another host: cpu_vendor {vendor} → {here['cpu_vendor']}"), outcomes[4].why
    assert outcomes[5].why.startswith("the run's host did not record its CPU vendor"), outcomes[5].why
    # each within the Bonferroni bound, but jointly far out: the χ² test calls them different
    many = judge([_outcome({"a": 2.5, "b": 2.5}, other) for _ in range(5)])
    assert all(o.verdict == DIFFERS and "together the 5 rerun(s) differ" in o.why for o in many), many[0].why
    calm = judge([_outcome({"a": 0.5, "b": 1.0}, other) for _ in range(5)])
    assert all(o.verdict == NOISE for o in calm)
    failed = judge([_outcome({}, other, diff=float("inf"), error="rerun failed: boom")])[0]
    assert failed.verdict == DIFFERS and failed.why == "rerun failed: boom"


def test_the_inverse_model_does_not_depend_on_which_task_ran_first():
    """V-R2W (write-C, 300-step episodes) and D-R2R (corner-NE) share the agent Reacher2: a
    process that ran D-R2R first reused its inverse model for V-R2W, so a V-R2W run alone gave
    other returns (found by `verify --rerun`). Both now explore in the same fixed task."""
    import torch

    from xdio_bench.evaluation import protocol
    from xdio_bench.evaluation.bco import BCOConfig
    from xdio_bench.tasks import get_task

    tiny = BCOConfig(exploration_steps=500, inverse_steps=20, policy_steps=20, eval_episodes=1)
    weights = []
    for name in ("V-R2W", "D-R2R"):
        protocol._INVERSE_CACHE.clear()
        model = protocol.inverse_model_for(get_task(name), 0, tiny)
        weights.append(torch.cat([p.detach().ravel() for p in model.model.parameters()]))
    protocol._INVERSE_CACHE.clear()
    assert torch.equal(weights[0], weights[1])
