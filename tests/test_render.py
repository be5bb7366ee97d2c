"""`xdio-bench render`: bodies put into recorded states, where they are drawn, and a short film."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import xdio_bench  # noqa: F401
from xdio_bench.cli import app
from xdio_bench.data.store import load_trajectories
from xdio_bench.tasks import DOMAINS, get_task

runner = CliRunner()


def _gl_works() -> str | None:
    """None if an offscreen frame renders (in a child process: a broken GL can abort), else why."""
    code = (
        "import xdio_bench; from xdio_bench.tasks import DOMAINS; "
        "e = DOMAINS['Reacher2'].make(render_mode='rgb_array', width=64, height=64); e.reset(seed=0); "
        "assert e.render().std() > 0"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    if done.returncode == 0:
        return None
    return (done.stderr.strip().splitlines() or [f"exit {done.returncode}"])[-1]


@pytest.fixture(scope="module")
def gl():
    reason = _gl_works()
    if reason:
        pytest.skip(f"no offscreen GL backend (MUJOCO_GL=egl or osmesa): {reason}")


@pytest.mark.parametrize("domain", list(DOMAINS))
def test_set_body_state_inverts_the_observation(domain):
    """A recorded state put into the body reads back as itself, and for the arms the simulated
    fingertip is where forward kinematics of the *state* puts it (θ1's viewpoint offset undone)."""
    spec = DOMAINS[domain]
    task = next(t for t in spec.tasks if t in ("corner-SW", "arc-225"))
    env = spec.make(task)
    states = load_trajectories(domain, task).states[0].astype(np.float64)
    body = env.state_structure.body
    for state in states[:: max(1, len(states) // 6)]:
        env.set_body_state(state[body], state[env.state_structure.goal])
        np.testing.assert_allclose(env._get_obs(), state, atol=1e-6, rtol=0)
        if spec.family == "reacher":
            # 0.1 µm: a float32 image keypoint, unprojected through the nearest dial camera's
            # perspective (depth 4 cm), is off by up to 7e-9 m; raw joint angles by under 1e-9
            np.testing.assert_allclose(env.fingertip, env.task_space_position(state[body])[0], atol=1e-7)
    env.close()


@pytest.mark.parametrize("domain", ["Reacher2ThirdPerson", "Reacher3"])
def test_fingertip_is_drawn_where_forward_kinematics_puts_it(gl, domain):
    """Golden check: paint the fingertip site magenta, put the arm into states, render, and find
    the magenta pixels at the projection of the fingertip computed from the state alone. Were the
    third-person offset not undone, the arm would be drawn turned by pi, far from that pixel."""
    from xdio_bench.render import project_to_pixels

    env = DOMAINS[domain].make("wall-N", render_mode="rgb_array", width=240, height=240)
    site = env._fingertip_id
    env.model.site_rgba[site] = (1.0, 0.0, 1.0, 1.0)
    env.model.site_size[site, 0] = 0.02
    rng = np.random.default_rng(0)
    n = env.n_links
    for _ in range(4):
        angles = rng.uniform(-2.5, 2.5, n)
        angles[0] += env.base_angle_offset  # the reported θ1 of this viewpoint
        body = np.concatenate([angles, np.zeros(n)])
        env.set_body_state(body)
        frame = np.asarray(env.render()).astype(int)
        tip = env.task_space_position(body)[0]
        if np.linalg.norm(tip) < 0.08:
            continue
        expected = project_to_pixels(env, np.array([[tip[0], tip[1], 0.01]]))[0]
        red, green, blue = frame[..., 0], frame[..., 1], frame[..., 2]  # magenta, whatever the shading
        magenta = (red - green > 60) & (blue - green > 60) & (np.abs(red - blue) < 40)
        rows, cols = np.nonzero(magenta)
        assert len(rows) > 10, "the fingertip marker is not in the frame"
        found = np.array([cols.mean(), rows.mean()])
        assert np.linalg.norm(found - expected) < 3.0, (found, expected)
        mirrored = project_to_pixels(env, np.array([[-tip[0], -tip[1], 0.01]]))[0]
        assert np.linalg.norm(found - mirrored) > 15.0
    env.close()


def test_render_a_short_run(gl, tmp_path):
    """V-R2W with the named moment-matching entry at a tiny BCO budget: the files appear under --out only, the
    video has three non-blank panels, and the policy's panel is not a copy of the demo's."""
    import imageio.v2 as imageio

    config = tmp_path / "cfg" / "tiny.yaml"
    config.parent.mkdir()
    config.write_text("exploration_steps: 2000\ninverse_steps: 150\npolicy_steps: 150\n")
    out = tmp_path / "out"
    result = runner.invoke(
        app,
        [
            "render",
            "moment-matching-named",
            "--task",
            "V-R2W",
            "--seed",
            "0",
            "--out",
            str(out),
            "--size",
            "96",
            "--fps",
            "10",
            "--config",
            str(config),
        ],
        env={"COLUMNS": "300"},
    )
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cfg", "out"]
    folder = out / "moment-matching-named"
    stem = "V-R2W-seed0-write-C"
    assert sorted(p.name for p in folder.iterdir()) == sorted(
        f"{stem}{suffix}" for suffix in (".mp4", ".gif", ".json", "-paths.png")
    )
    meta = json.loads((folder / f"{stem}.json").read_text())
    frames = [np.asarray(f) for f in imageio.get_reader(folder / f"{stem}.mp4")]
    assert len(frames) == meta["frames"] == max(meta["panel_lengths"]) + 10
    assert frames[0].shape == (96, 3 * 96, 3)
    # At --fps 10 the GIF has every frame; Pillow merges the repeated ones (the held end) into one.
    assert max(meta["panel_lengths"]) <= len(imageio.mimread(folder / f"{stem}.gif")) <= meta["frames"]
    panels = [[f[16:, 96 * k : 96 * (k + 1)].astype(float) for f in frames] for k in range(3)]
    for panel in panels:
        assert all(p.std() > 5.0 for p in panel), "a blank panel"
        # The arm moves: the panel's first and last frames differ.
        assert np.abs(panel[0] - panel[-1]).mean() > 0.5
    assert max(np.abs(a - c).mean() for a, c in zip(panels[0], panels[2])) > 0.5
    assert meta["map_error_m"] < 0.01  # moment-matching recovers V-R2W's constant shift
    assert meta["recorded_return"] is None  # another BCO budget: not the leaderboard's policy
    assert (folder / f"{stem}-paths.png").stat().st_size > 10_000


def test_render_user_errors_are_one_line(tmp_path):
    for args, culprit in (
        (["--task", "V-R2R", "--split", "inference-9"], "inference-9"),
        (["--task", "V-R9"], "V-R9"),
        (["--task", "V-R2R", "--size", "33"], "--size"),
        (["--task", "V-R2R", "--protocol", "peeking"], "--protocol must be one of"),
    ):
        result = runner.invoke(
            app, ["render", "moment-matching", "--out", str(tmp_path / "o"), *args], env={"COLUMNS": "300"}
        )
        assert result.exit_code == 2 and culprit in result.output and "Traceback" not in result.output
    result = runner.invoke(
        app, ["render", "no-such-method", "--task", "V-R2R", "--out", str(tmp_path / "o")], env={"COLUMNS": "300"}
    )
    assert result.exit_code == 2 and "no-such-method" in result.output
    assert not (tmp_path / "o").exists()


def test_leaderboard_entry_resolves_with_its_settings():
    from xdio_bench.render import bco_config, resolve_source, slug

    source = resolve_source("xdio-k5-named")
    assert source.method.name == "xdio" and source.entry == "xdio-k5-named" and source.num_demos == 5
    assert source.protocol == "named"  # an entry is filmed in its runs' protocol
    assert resolve_source("cca").protocol == "anonymous" and resolve_source("cca", protocol="anonymous").entry == "cca"
    method = resolve_source("if", board=Path("/nonexistent"), protocol="named")
    assert method.protocol == "named" and method.entry == "if-named"
    with pytest.raises(ValueError, match="the entry 'xdio-k5-named' was run in the named protocol"):
        resolve_source("xdio-k5-named", protocol="anonymous")
    assert bco_config(source, get_task("M-R2R")).policy_steps == 4000
    assert slug("my_pkg.mod:Class v2") == "my_pkg.mod-Class-v2"


@pytest.mark.slow
def test_render_reproduces_the_leaderboards_episode(gl, tmp_path):
    """With the entry's own BCO budget the filmed policy episode is the one the entry recorded."""
    from xdio_bench.render import render, resolve_source

    (r,) = render(resolve_source("moment-matching-named"), "V-R2R", 0, tmp_path, size=64)
    assert r.recorded_return is not None
    assert r.policy_return == pytest.approx(r.recorded_return, abs=1e-9)


@pytest.mark.parametrize("domain", ["Ant4", "HalfCheetah"])
def test_the_camera_follows_a_legged_body(gl, domain):
    """A demo walks 5 m: replayed, its torso is drawn inside the frame at its start and its end."""
    from xdio_bench.render import project_to_pixels, replay_frames

    env = DOMAINS[domain].make("arc-135", render_mode="rgb_array", width=120, height=120)
    states = load_trajectories(domain, "arc-135").states[0]
    for state in (states[0], states[-1]):
        replay_frames(env, state[None])
        column, row = project_to_pixels(env, env.data.xpos[1][None])[0]
        assert 20 < column < 100 and 10 < row < 110, (column, row)
    env.close()
