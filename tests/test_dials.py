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
from xdio_bench.envs.reacher_camera import CAMERA_LEVELS, VC_LEVEL, PinholeCamera
from xdio_bench.tasks import DIALS, DOMAINS, TASKS, board_tasks, get_domain, get_task

LEVELS = [key for levels in DIALS.values() for key in levels]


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
    assert CAMERA_LEVELS[VC_LEVEL] == PinholeCamera() == get_domain("Reacher2Camera").make().camera
    for dial in DIALS.values():
        assert [get_task(k).board for k in dial].count(True) == 1


def test_every_camera_keeps_the_arm_in_front_and_the_perspective_grows_level_by_level():
    ratios = []
    for camera in CAMERA_LEVELS:
        depth = _depths(camera)
        assert depth.min() > 0.02, camera  # every keypoint the arm can reach is in front
        ratios.append(depth.max() / depth.min())
    assert ratios[0] < 1.05 and all(a < b for a, b in zip(ratios, ratios[1:])), ratios


def test_the_straight_down_camera_sees_a_similarity_transform_of_the_plane():
    camera = CAMERA_LEVELS[0]
    points = _workspace()
    uv, _ = camera.project(points, np.zeros_like(points))
    d_world = np.linalg.norm(points[1:, :2] - points[:-1, :2], axis=1)
    d_image = np.linalg.norm(uv[1:] - uv[:-1], axis=1)
    np.testing.assert_allclose(d_image, d_world * (camera.focal / camera.distance), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("level", range(len(CAMERA_LEVELS)))
def test_each_camera_level_determines_the_arm_exactly(level):
    domain = next(d for d in DOMAINS.values() if d.kwargs.get("camera", PinholeCamera()) == CAMERA_LEVELS[level]
                  and d.entry_point.endswith("ReacherCameraEnv"))
    env = domain.make()
    rng = np.random.default_rng(level)
    joints = np.column_stack([rng.uniform(-np.pi + 1e-3, np.pi, 300), rng.uniform(-3, 3, 300),
                              rng.normal(0, 5, 300), rng.normal(0, 5, 300)])
    np.testing.assert_allclose(env.joint_states(env.observe_joints(joints)), joints, atol=1e-7)


def test_the_board_and_evals_default_hold_the_board_tasks_only():
    from xdio_bench.leaderboard.board import task_ids

    boards = {t.env_id for t in board_tasks()}
    assert not boards & {get_task(k).env_id for k in LEVELS if not get_task(k).board}
    assert set(task_ids()) == boards
    assert {t.env_id for t in available_tasks()} <= boards


def test_list_keeps_every_id_whole_in_80_columns():
    exe = str(Path(sys.executable).parent / "xdio-bench")
    out = subprocess.run([exe, "list"], capture_output=True, text=True, check=True,
                         env={**os.environ, "COLUMNS": "80"}).stdout
    assert max(len(line) for line in out.splitlines()) <= 80
    for env_id in [t.env_id for t in TASKS.values()] + [d.env_id for d in DOMAINS.values()]:
        assert env_id in out, env_id
    for name, levels in DIALS.items():
        assert name in out
