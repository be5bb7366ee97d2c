"""The dials (docs/dials.md): each level a registered task with its data; the viewpoint dial's
cameras keep the arm in front of them and grow in perspective; a level that is a board task is
that task; the board and `eval`'s defaults show the board's tasks only; `xdio-bench list` keeps
every id whole in 80 columns."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import gymnasium
import numpy as np
import pytest

import xdio_bench  # noqa: F401
from xdio_bench.data.store import available_tasks, load_trajectories
from xdio_bench.envs.reacher_camera import PinholeCamera
from xdio_bench.tasks import CAMERA_LEVELS, DIALS, DOMAINS, TASKS, VC_LEVEL, board_tasks, get_domain, get_task

LEVELS = [key for levels in DIALS.values() for key in levels]
CAMERA_DOMAINS = [get_task(k).expert for k in DIALS["viewpoint-reach"]]
CAMERAS = [get_domain(d).make().camera for d in CAMERA_DOMAINS]


def _workspace(radius: float = 0.3, n: int = 60) -> np.ndarray:
    """Points of the arm's plane within its reach (elbow and fingertip lie there)."""
    r, a = np.meshgrid(np.sqrt(np.linspace(0, 1, n)) * radius, np.linspace(0, 2 * np.pi, 2 * n))
    return np.stack([(r * np.cos(a)).ravel(), (r * np.sin(a)).ravel(), np.full(r.size, 0.01)], axis=1)


def _depths(camera: PinholeCamera) -> np.ndarray:
    return ((_workspace() - camera.position) @ camera.rotation.T)[:, 2]


def test_every_level_is_a_registered_task_with_its_data():
    assert set(LEVELS) <= set(TASKS)
    for key in LEVELS:
        task = get_task(key)
        assert task.env_id in gymnasium.registry
        for split in task.splits:
            assert len(load_trajectories(task.expert, task.domain_task(split)).states) == 200


def test_a_level_that_is_a_board_task_is_that_task():
    assert DIALS["viewpoint-reach"][VC_LEVEL] == "VC-R2R" and DIALS["viewpoint-letter"][VC_LEVEL] == "VC-R2W"
    assert CAMERA_DOMAINS[VC_LEVEL] == "Reacher2Camera" and CAMERAS[VC_LEVEL] == PinholeCamera()
    assert [PinholeCamera(**c) for c in CAMERA_LEVELS] == CAMERAS
    assert [get_task(k).expert for k in DIALS["viewpoint-letter"]] == CAMERA_DOMAINS
    for dial in DIALS.values():
        assert [get_task(k).board for k in dial].count(True) == 1


def test_every_camera_keeps_the_arm_in_front_and_the_perspective_grows_level_by_level():
    ratios = []
    for camera in CAMERAS:
        depth = _depths(camera)
        assert depth.min() > 0.02, camera  # every keypoint the arm can reach is in front
        ratios.append(depth.max() / depth.min())
    assert ratios[0] < 1.05 and all(a < b for a, b in zip(ratios, ratios[1:])), ratios


def test_the_straight_down_camera_sees_a_similarity_transform_of_the_plane():
    camera = CAMERAS[0]
    points = _workspace()
    uv, _ = camera.project(points, np.zeros_like(points))
    d_world = np.linalg.norm(points[1:, :2] - points[:-1, :2], axis=1)
    d_image = np.linalg.norm(uv[1:] - uv[:-1], axis=1)
    np.testing.assert_allclose(d_image, d_world * (camera.focal / camera.distance), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("level", range(len(CAMERA_LEVELS)))
def test_each_camera_level_determines_the_arm_exactly(level):
    env = get_domain(CAMERA_DOMAINS[level]).make()
    rng = np.random.default_rng(level)
    joints = np.column_stack(
        [rng.uniform(-np.pi + 1e-3, np.pi, 300), rng.uniform(-3, 3, 300), rng.normal(0, 5, 300), rng.normal(0, 5, 300)]
    )
    np.testing.assert_allclose(env.joint_states(env.observe_joints(joints)), joints, atol=1e-7)


def test_the_board_and_evals_default_hold_the_board_tasks_only():
    from xdio_bench.leaderboard.board import task_ids

    boards = {t.env_id for t in board_tasks()}
    assert not boards & {get_task(k).env_id for k in LEVELS if not get_task(k).board}
    assert set(task_ids()) == boards
    assert {t.env_id for t in available_tasks()} <= boards


def test_list_keeps_every_id_whole_in_80_columns():
    exe = str(Path(sys.executable).parent / "xdio-bench")
    out = subprocess.run(
        [exe, "list"], capture_output=True, text=True, check=True, env={**os.environ, "COLUMNS": "80"}
    ).stdout
    assert max(len(line) for line in out.splitlines()) <= 80
    for env_id in [t.env_id for t in TASKS.values()] + [d.env_id for d in DOMAINS.values()]:
        assert env_id in out, env_id
    for name, _levels in DIALS.items():
        assert name in out


def _entry(name, method, per_level, oracle=False, protocol="anonymous"):
    """An entry with the given per-level per-seed scores (one split), summaries recomputed."""
    from xdio_bench.evaluation.stats import summarise
    from xdio_bench.leaderboard import Entry

    config = {
        "settings": {"num_demos": None, "num_proxy": None, "alpha_iterations": 0, "overrides": {}, "protocol": protocol}
    }
    summary = {
        t: {**summarise(np.array(s, dtype=float)), "success_rate": 1.0, "n_failed": 0, "map_error": None}
        for t, s in per_level.items()
    }
    return Entry(
        name,
        {"method": method, "config": config, "runs": []},
        None,
        oracle,
        summary,
        {t: {i: [x] for i, x in enumerate(s)} for t, s in per_level.items()},
    )


def _morphology_board(levels_of_b: int | None = None):
    from xdio_bench.leaderboard import Board

    levels = [get_task(k).env_id for k in DIALS["morphology"]]  # N2 .. N6
    ceiling = {t: [1.0] * 5 for t in levels}
    free = {t: [0.2] * 5 for t in levels}  # headroom 0.8 everywhere
    # A keeps all of it to N4 and loses it after; B keeps 0.55 of it everywhere
    kept = [1.0, 1.0, 1.0, 0.6, 0.1]
    a = {t: [0.2 + 0.8 * r + d for d in (-0.01, 0.0, 0.01, 0.0, 0.0)] for r, t in zip(kept, levels)}
    b = {t: [0.2 + 0.8 * 0.55] * 5 for t in levels[:levels_of_b]}
    # the learning-free maps the dials suite runs in this track: random everywhere, identity and
    # moment matching on the 2-link level
    lower = {levels[0]: [0.1] * 5}
    return Board(
        {
            "ground-truth": _entry("ground-truth", "ground-truth", ceiling, oracle=True),
            "random": _entry("random", "random", free),
            "identity": _entry("identity", "identity", lower),
            "moment-matching": _entry("moment-matching", "moment-matching", lower),
            "a": _entry("a", "a", a),
            "b": _entry("b", "b", b),
            # runs on M-R2R (N3), the board's task, alone: a board cell, not a curve
            "a-ablation": _entry("a-ablation", "a-ablation", {levels[1]: [0.9] * 5}),
        }
    ), levels


def test_retained_headroom_area_and_breaking_point_are_what_the_definitions_give():
    from xdio_bench.leaderboard.dials import dial_table

    board, levels = _morphology_board()
    table = dial_table(board, "morphology")
    a, b = table["curves"]["a"], table["curves"]["b"]
    assert list(table["curves"]) == ["a", "b"]  # ranked by area
    assert (a["rank"], b["rank"]) == (1, 2) and table["level_ids"] == levels
    np.testing.assert_allclose([a["retained"][t] for t in levels], [1.0, 1.0, 1.0, 0.6, 0.1], atol=1e-12)
    assert a["area"] == pytest.approx(0.74) and b["area"] == pytest.approx(0.55)
    assert a["breaking_point"] == "N6"
    assert b["breaking_point"] is None and b["breaking_point_ci"] == [None, None]
    assert a["area_ci"][0] <= a["area"] <= a["area_ci"][1] and a["area_ci"][1] - a["area_ci"][0] < 0.02


def test_no_summaries_while_a_level_lacks_runs_a_ceiling_or_a_learning_free_map():
    from xdio_bench.leaderboard.dials import dial_table

    board, levels = _morphology_board(levels_of_b=3)
    table = dial_table(board, "morphology")
    assert table["curves"]["b"]["area"] is None and table["curves"]["b"]["missing"] == levels[3:]
    assert list(table["curves"]) == ["a", "b"]  # a curve without summaries ranks after those with them
    assert table["curves"]["b"]["rank"] is None  # no area, no rank
    del board.entries["ground-truth"].per_seed[levels[4]]
    del board.entries["ground-truth"].summary[levels[4]]
    table = dial_table(board, "morphology")
    assert table["unreferenced_levels"] == ["N6"] and all(c["area"] is None for c in table["curves"].values())
    board, _ = _morphology_board()
    del board.entries["identity"]  # the suite runs identity on N2: without it, N2's axis is not drawn
    assert dial_table(board, "morphology")["unreferenced_levels"] == ["N2"]


def test_dials_command_prints_the_shipped_board_and_its_json():
    import json

    from typer.testing import CliRunner

    from xdio_bench.cli import app

    runner = CliRunner()
    result = runner.invoke(app, ["dials", "--json"])
    assert result.exit_code == 0, result.output
    assert set(json.loads(result.output)) == set(DIALS)
    result = runner.invoke(app, ["dials", "--protocol", "named"], env={"COLUMNS": "200"})
    assert result.exit_code == 0 and "morphology (named track)" in result.output
    result = runner.invoke(app, ["dials", "--protocol", "anonymus"], env={"COLUMNS": "200"})
    assert result.exit_code == 2 and "anonymus" in result.output


def test_the_results_doc_prints_each_curve_its_summaries_and_what_is_missing():
    from xdio_bench.leaderboard.dials import dial_markdown, dial_table

    board, levels = _morphology_board(levels_of_b=3)
    text = dial_markdown(dial_table(board, "morphology"), "figures/dial-morphology.svg")
    rows = {line.split(" | ")[0].lstrip("| "): line for line in text.splitlines() if line.startswith("| ")}
    assert "![morphology](figures/dial-morphology.svg)" in text
    assert rows["ceiling (ground-truth)"].count("1.00") == len(levels)
    # a's retained-headroom row ends with its area and breaking point; b has none (no runs on N5, N6)
    a_rows = [line for line in text.splitlines() if line.startswith("| a |")]
    assert a_rows[1].endswith("| N6 [N6, N6] |") and "| 0.74 [" in a_rows[1]
    assert [line for line in text.splitlines() if line.startswith("| b |")][1].endswith("| — | — |")
    assert "No summaries yet for b (no runs on M-R2R-N5, M-R2R-N6)." in text


def test_a_dial_figure_is_the_same_bytes_each_time():
    from xdio_bench.leaderboard.dials import dial_table
    from xdio_bench.leaderboard.figures import dial_figure

    board, _ = _morphology_board()
    table = dial_table(board, "morphology")
    assert dial_figure(table) == dial_figure(table)
