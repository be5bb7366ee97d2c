"""Re-run verification of a shipped entry: one cheap run (moment-matching on V-R2W, ~20 s)."""

from __future__ import annotations

import copy
import re
import json
import shutil
from pathlib import Path

import numpy as np
from typer.testing import CliRunner

from xdio_bench.cli import app
from xdio_bench.evaluation.results import summarise_runs
from xdio_bench.evaluation.scoring import normalised_score
from xdio_bench.data.store import shipped_references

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
            split["score"] = normalised_score(split["mean_return"], refs["random"]["mean_return"],
                                              refs["expert"]["mean_return"])
            r["score"] = split["score"]
    tampered["summary"] = summarise_runs(tampered["runs"])
    tampered["run_provenance"] = [{"provenance": {"cpu_capability": "AVX512"}, "runs": [[task, seed]]}]
    board = tmp_path / "board"
    (board / "results").mkdir(parents=True)
    (board / "cards").mkdir()
    (board / "results" / "moment-matching-named.json").write_text(json.dumps(tampered))
    shutil.copy(ROOT / "cards" / "moment-matching-named.yaml", board / "cards")
    result = runner.invoke(app, ["verify", "moment-matching-named", "--board", str(board)], env={"COLUMNS": "300"})
    assert result.exit_code == 0 and f"valid ({len(tampered['runs'])} runs" in result.output  # validation alone cannot tell
    result = runner.invoke(app, ["verify", "moment-matching-named", "--board", str(board), "--rerun", "1",
                                 "--task", "V-R2W"], env={"COLUMNS": "300"})
    assert result.exit_code == 1, result.output
    assert "re-running 1 run(s) drawn with --sample-seed 0: V-R2W-v0 seed" in result.output
    assert re.search(r"DIFFERENT max \|Δ return\| 0\.5 \(score recorded", result.output), result.output
    assert "0/1 re-runs reproduce" in result.output
    assert "of the differing runs' hosts: AVX512" in result.output, result.output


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
