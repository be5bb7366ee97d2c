"""See what a state map does: videos and task-space plots of one (method, task, seed) run.

``xdio-bench render METHOD --task T --seed S --out DIR`` calls :func:`render`, which writes, per
inference split, under ``DIR/<entry>/`` (``<entry>``: :func:`slug` of the method's name):

* ``<task>-seed<S>-<split>.mp4`` and ``.gif``: three panels side by side,
  (a) the expert's demonstration in its own domain,
  (b) that demonstration *mapped* by the method's state map, replayed in the agent's domain,
  (c) the BCO policy trained on the mapped demonstrations, in the agent's domain;
* ``<task>-seed<S>-<split>-paths.png``: the task-space paths of the three (fingertip for the
  arms, torso xy for the legged bodies) over the task's goals;
* ``<task>-seed<S>-<split>.json``: what was filmed (returns, map error, timings, files).

Panels (a) and (b) are replays, not simulations: each state is put into the body with the env's
``set_body_state`` (the observation inverted into ``qpos``/``qvel``; the third-person arm's θ1
offset taken off) and rendered, with no physics step. Every body's state holds all of its
``qpos`` and ``qvel`` (the ants': torso position, orientation quaternion and joint angles, then
the velocities), so nothing is filled in, except that a mapped ant quaternion is normalised
(identity if it is zero). Panel (c) is the policy's evaluation episode ``--episode`` (0: the
first of those ``xdio-bench eval`` scores), run with physics, then replayed the same way.

The policy comes from the protocol's own functions (``fit_map``, ``inverse_model_for``,
``imitate``) with ``xdio-bench eval``'s seeding, so a leaderboard entry's recorded return of that
episode is reproduced (on the platform that recorded it) and written beside the video.
"""

from __future__ import annotations

import math
import re
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from xdio_bench._io import atomic_write_json, read_json
from xdio_bench.envs.locomotion import LocomotionEnv
from xdio_bench.evaluation.anonymity import DEFAULT_PROTOCOL, check_protocol, file_suffix, settings_protocol
from xdio_bench.evaluation.bco import BCOConfig, task_config
from xdio_bench.evaluation.config import check_option
from xdio_bench.families import get_family
from xdio_bench.methods import CorrespondenceMethod, MethodError, resolve_method
from xdio_bench.tasks import CrossDomainTask, get_task

LEADERBOARD = Path("leaderboard") / "results"
PANEL_TITLES = ("expert demo", "mapped demo (replayed)", "BCO policy")


class RenderError(ValueError):
    """A bad render request: unknown split, demo index out of range, odd frame size."""


# -- what to run ------------------------------------------------------------------------------
@dataclass(frozen=True)
class RenderSource:
    """A method to film, with the settings of the run being filmed."""

    method: CorrespondenceMethod
    entry: str  # the output folder's name (a slug)
    spec: str  # what the user named
    num_demos: int | None = None
    num_proxy: int | None = None
    alpha_iterations: int = 0
    overrides: dict[str, Any] = field(default_factory=dict)
    results: dict[str, Any] | None = None  # the leaderboard entry, if one was named
    protocol: str = DEFAULT_PROTOCOL  # what the method is handed (an entry's: its settings')


def slug(name: str) -> str:
    """A file-name-safe form of a method's name: runs of other characters become ``-``."""
    cleaned = re.sub(r"[^A-Za-z0-9._-]+", "-", name).strip("-.")
    return cleaned or "method"


def resolve_source(name: str, board: Path = LEADERBOARD, protocol: str | None = None) -> RenderSource:
    """``name`` as a leaderboard entry (``board/<name>.json``: its ``method_spec``, settings and
    protocol), a reference name, ``package.module:Class`` or an entry point (in ``protocol``,
    default the anonymous one, as ``eval``)."""
    entry_file = board / f"{name}.json"
    if "/" not in name and ":" not in name and entry_file.is_file():
        results = read_json(entry_file)
        if not isinstance(results, dict) or "method_spec" not in results:
            raise RenderError(f"{entry_file}: not a results file (no method_spec)")
        settings = results.get("config", {}).get("settings", {})
        recorded = settings_protocol(settings)
        if protocol is not None and check_protocol(protocol) != recorded:
            raise RenderError(f"--protocol {protocol}: the entry {name!r} was run in the {recorded} protocol")
        return RenderSource(
            resolve_method(results["method_spec"]),
            slug(name),
            name,
            settings.get("num_demos"),
            settings.get("num_proxy"),
            int(settings.get("alpha_iterations") or 0),
            dict(settings.get("overrides") or {}),
            results,
            recorded,
        )
    method = resolve_method(name)
    protocol = check_protocol(protocol or DEFAULT_PROTOCOL)
    return RenderSource(method, slug(method.name) + file_suffix(protocol), name, protocol=protocol)


def bco_config(source: RenderSource, task: CrossDomainTask) -> BCOConfig:
    """The BCO configuration of the filmed run: the entry's recorded one for this task, else what
    ``xdio-bench eval`` would use with the same settings."""
    recorded = (source.results or {}).get("config", {}).get("bco", {}).get(task.env_id)
    if recorded:
        fields: dict[str, Any] = {k: tuple(v) if isinstance(v, list) else v for k, v in recorded.items()}
        return BCOConfig(**fields)
    return task_config(task, **{"alpha_iterations": source.alpha_iterations, **source.overrides})


# -- frames -----------------------------------------------------------------------------------
def make_render_env(task: CrossDomainTask, role: str, split: str, size: int) -> Any:
    """The unwrapped env of ``role``'s domain on ``split``, rendering ``size`` x ``size`` frames."""
    return task.make(domain=role, task=split, render_mode="rgb_array", width=size, height=size)


def replay_frames(env: Any, states: np.ndarray) -> list[np.ndarray]:
    """Render each full state (body then goal dims) put into the body by ``set_body_state``.

    The legged bodies walk 5 m: the camera's look-at point follows the torso in the horizontal
    plane (Gymnasium's renderer forces a free camera, whose ``trackbodyid`` does not track).
    """
    structure = env.state_structure
    follow = isinstance(env, LocomotionEnv)
    frames = []
    for state in np.asarray(states, dtype=np.float64):
        env.set_body_state(state[structure.body], state[structure.goal])
        if follow:
            if env.mujoco_renderer.viewer is None:
                env.render()  # the first render builds the viewer and its camera
            env.mujoco_renderer.viewer.cam.lookat[:2] = env.data.xpos[1, :2]
        frames.append(np.asarray(env.render()).copy())
    return frames


def project_to_pixels(env: Any, points: np.ndarray) -> np.ndarray:
    """Pixel (column, row) of world points in the env's last rendered frame (its free camera).

    Uses the OpenGL camera MuJoCo built for that frame, so it is what was drawn: a check that a
    body stands where forward kinematics puts it (``tests/test_render.py``).
    """
    viewer = env.mujoco_renderer.viewer
    if viewer is None:
        raise RenderError("render a frame first: the camera is set up by the first render")
    import mujoco

    # A mono frame is drawn from the average of the scene's two eye cameras (they sit ±ipd/2 apart).
    cam = mujoco.mjv_averageCamera(viewer.scn.camera[0], viewer.scn.camera[1])
    pos, forward, up = (np.asarray(v, dtype=np.float64) for v in (cam.pos, cam.forward, cam.up))
    right = np.cross(forward, up)
    width, height = env.width, env.height
    half_height = (cam.frustum_top - cam.frustum_bottom) / 2.0
    half_width = cam.frustum_width if cam.frustum_width > 0 else half_height * width / height
    v = np.atleast_2d(points) - pos
    depth = v @ forward
    x = (v @ right) * cam.frustum_near / depth
    y = (v @ up) * cam.frustum_near / depth
    column = (x - (cam.frustum_center - half_width)) / (2.0 * half_width) * width
    row = (cam.frustum_top - y) / (cam.frustum_top - cam.frustum_bottom) * height
    return np.stack([column, row], axis=1)


def _label(frame: np.ndarray, text: str) -> np.ndarray:
    from PIL import Image, ImageDraw

    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image)
    box = draw.textbbox((4, 3), text)
    draw.rectangle((box[0] - 3, box[1] - 2, box[2] + 3, box[3] + 2), fill=(255, 255, 255))
    draw.text((4, 3), text, fill=(0, 0, 0))
    return np.asarray(image)


def compose(panels: Sequence[list[np.ndarray]], labels: Sequence[str], hold: int = 0) -> list[np.ndarray]:
    """Panels side by side, frame by frame; a shorter panel holds its last frame, and the whole
    holds its last frame ``hold`` more times (the end of an episode is what one looks for)."""
    n = max(len(p) for p in panels)
    frames = []
    for i in range(n):
        row = [_label(p[min(i, len(p) - 1)], text) for p, text in zip(panels, labels)]
        frames.append(np.concatenate(row, axis=1))
    return frames + [frames[-1]] * hold


def write_video(frames: list[np.ndarray], mp4: Path, gif: Path, fps: int) -> None:
    """MP4 (H.264 through imageio-ffmpeg) and GIF (pillow) of the same frames."""
    import imageio.v2 as imageio

    mp4.parent.mkdir(parents=True, exist_ok=True)
    with imageio.get_writer(
        mp4,
        fps=fps,
        codec="libx264",
        macro_block_size=2,
        ffmpeg_log_level="error",
        output_params=["-pix_fmt", "yuv420p"],
    ) as writer:
        for frame in frames:
            writer.append_data(frame)
    # At most 10 frames a second in the GIF: a GIF is a preview (a 400-step episode of the legged
    # bodies is ~7 MB at 20); the MP4 keeps every frame.
    step = max(1, round(fps / 10))
    imageio.mimsave(gif, frames[::step], duration=1000.0 * step / fps, loop=0)


# -- task-space paths -------------------------------------------------------------------------
def task_space_path(env: Any, states: np.ndarray, start_angle: float | None = None) -> np.ndarray:
    """The fingertip (arms) or torso xy (legged bodies) along full ``states``. The cheetah's state
    has its position along its track only: the track runs from ``start_angle`` (default: the
    centre of the task's arc) to the goal."""
    body = np.asarray(states, dtype=np.float64)[:, env.state_structure.body]
    if hasattr(env, "task_space_position"):
        return env.task_space_position(body)
    angle = math.radians(env.arc_center_deg) if start_angle is None else start_angle
    return env.goal[None] - body[:, :1] * np.array([[math.cos(angle), math.sin(angle)]])


def plot_paths(
    path: Path, task: CrossDomainTask, split: str, agent_env: Any, paths: dict[str, np.ndarray], title: str
) -> None:
    """The paths of the expert demo, the mapped demo and the policy over the task's goals."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.2, 5.2), dpi=100)
    # Widest first: where a map is exact the three paths coincide and all stay visible.
    styles = {
        "expert demo": ("tab:blue", "-", 4.0, 0.45),
        "mapped demo": ("tab:orange", "--", 2.2, 0.9),
        "BCO policy": ("tab:green", "-", 1.1, 1.0),
    }
    for name, xy in paths.items():
        colour, line, width, alpha = styles[name]
        ax.plot(xy[:, 0], xy[:, 1], line, color=colour, lw=width, alpha=alpha, label=name)
        ax.plot(*xy[0], "o", color=colour, ms=5)
        ax.plot(*xy[-1], "s", color=colour, ms=5)
    if get_family(task.domain("agent").family).planar_goals:
        goals = agent_env.goals
        if len(goals) > 1:
            ax.plot(goals[:, 0], goals[:, 1], ":", color="grey", lw=1)
        for g in goals:
            ax.add_patch(matplotlib.patches.Circle(g, agent_env.goal_radius, color="tab:red", alpha=0.3))
        ax.plot(goals[:, 0], goals[:, 1], "x", color="tab:red", label="goal" + ("s" if len(goals) > 1 else ""))
        ax.add_patch(matplotlib.patches.Rectangle((-0.4, -0.4), 0.8, 0.8, fill=False, color="grey", lw=0.8))
        ax.set_xlim(-0.42, 0.42)
        ax.set_ylim(-0.42, 0.42)
    else:
        goal, r = agent_env.goal, agent_env.goal_radius
        ax.add_patch(matplotlib.patches.Circle(goal, r, color="tab:red", alpha=0.3, label="goal"))
        arc = math.radians(agent_env.arc_center_deg)
        ax.plot(
            *(goal + agent_env.start_radius * np.array([math.cos(arc), math.sin(arc)])),
            "^",
            color="grey",
            label="start (arc centre)",
        )
        ax.add_patch(matplotlib.patches.Circle(goal, agent_env.start_radius, fill=False, color="grey", lw=0.6, ls=":"))
        lim = agent_env.start_radius + 1.0
        ax.set_xlim(goal[0] - lim, goal[0] + lim)
        ax.set_ylim(goal[1] - lim, goal[1] + lim)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)


# -- the whole run ----------------------------------------------------------------------------
@dataclass
class RenderedSplit:
    split: str
    files: dict[str, Path]
    frames: int
    policy_return: float
    recorded_return: float | None
    map_error: float | None
    seconds: float


def _recorded_return(source: RenderSource, task: CrossDomainTask, seed: int, split: str, episode: int) -> float | None:
    for run in (source.results or {}).get("runs", []):
        if run.get("task") == task.env_id and run.get("seed") == seed and run.get("status") == "ok":
            returns = run.get("inference", {}).get(split, {}).get("returns", [])
            return float(returns[episode]) if episode < len(returns) else None
    return None


def render(
    source: RenderSource,
    task_name: str,
    seed: int,
    out: Path,
    *,
    splits: Sequence[str] | None = None,
    size: int = 240,
    fps: int | None = None,
    episode: int = 0,
    config: BCOConfig | None = None,
    progress: Callable[[str], None] | None = None,
) -> list[RenderedSplit]:
    """Film ``source``'s run on ``task_name`` with ``seed`` (see the module docstring); return
    what was written per split. ``config`` overrides the run's BCO configuration (a smaller
    budget for a quick look; the policy is then not the one eval scored)."""
    from xdio_bench.evaluation.problem import build_problem
    from xdio_bench.evaluation.protocol import MethodExit, fit_map, imitate, inverse_model_for, map_error
    from xdio_bench.rollout import run_episode
    from xdio_bench.seeding import bco_evaluation_seeds

    check_option("--seed", seed, 0)
    task = get_task(task_name)
    splits = list(splits) if splits else [task.inference_splits[0]]
    if "all" in splits:
        splits = list(task.inference_splits)
    for s in splits:
        if s not in task.inference_splits:
            raise RenderError(
                f"unknown inference split {s!r} for {task.env_id}; valid: {', '.join(task.inference_splits)}, all"
            )
    if size < 64 or size % 2:
        raise RenderError(f"--size must be an even number of pixels >= 64, got {size}")
    if fps is None:
        fps = get_family(task.domain("agent").family).render_fps
    if not 1 <= fps <= 120:
        raise RenderError(f"--fps must be in 1..120, got {fps}")
    own_config = config is None or config == bco_config(source, task)  # else: not eval's policy
    config = config or bco_config(source, task)
    oracle = getattr(source.method, "oracle", False)
    say = progress or (lambda message: None)

    start = time.perf_counter()
    problem, hidden = build_problem(task, seed=seed, num_proxy=source.num_proxy, num_demos=source.num_demos)
    if not 0 <= episode < problem.num_demos:
        raise RenderError(f"--episode must be in 0..{problem.num_demos - 1}, got {episode}")
    say(f"fitting {source.method.name} on {task.name} seed {seed}")
    try:
        state_map = fit_map(source.method, problem, seed, source.protocol)
    except MethodError as e:
        raise RenderError(str(e)) from None
    except MethodExit as e:  # its SystemExit or KeyboardInterrupt: no film, one line, as a failed run says
        raise RenderError(f"{source.method.name} on {task.env_id}: the fit raised {e}") from None
    say("training BCO (the inverse model, then each inference task's policy in order)")
    inverse = inverse_model_for(task, seed, config)
    setup_seconds = time.perf_counter() - start

    rendered = []
    name = f"{task.key}-seed{seed}"
    for imitation in imitate(
        task, problem, hidden, state_map, source.method.name, seed, config, inverse, oracle=oracle
    ):
        if imitation.split not in splits:  # trained only to advance BC's generator as eval does
            imitation.env.close()
            continue
        t0 = time.perf_counter()
        split = imitation.split
        rollout = run_episode(imitation.env, imitation.policy, bco_evaluation_seeds(seed, episode + 1)[episode])
        start_angle = getattr(imitation.env.unwrapped, "start_angle", None)
        imitation.env.close()
        expert_demo = problem.expert_inference[split][episode].astype(np.float64)
        mapped_demo = np.asarray(imitation.demos[episode], dtype=np.float64)

        say(f"rendering {split}")
        expert_env = make_render_env(task, "expert", split, size)
        agent_env = make_render_env(task, "agent", split, size)
        panels = [
            replay_frames(expert_env, expert_demo),
            replay_frames(agent_env, mapped_demo),
            replay_frames(agent_env, rollout.states),
        ]
        labels = (
            f"(a) expert demo: {task.expert}",
            f"(b) {'own demo' if oracle else 'mapped demo'}: {task.agent}",
            f"(c) BCO policy: {task.agent}",
        )
        frames = compose(panels, labels, hold=fps)
        files = {
            "mp4": out / source.entry / f"{name}-{split}.mp4",
            "gif": out / source.entry / f"{name}-{split}.gif",
            "paths": out / source.entry / f"{name}-{split}-paths.png",
            "json": out / source.entry / f"{name}-{split}.json",
        }
        write_video(frames, files["mp4"], files["gif"], fps)

        error = None if oracle else map_error(expert_env, agent_env, expert_demo, mapped_demo)
        paths = {
            "expert demo": task_space_path(expert_env, expert_demo),
            "mapped demo": task_space_path(agent_env, mapped_demo),
            "BCO policy": task_space_path(agent_env, rollout.states, start_angle),
        }
        title = (
            f"{source.entry} on {task.key} {split} ({task.domain_task(split)}), seed {seed}\n"
            f"demo {episode}; policy episode {episode}: return {rollout.episode_return:.2f}, "
            f"{'success' if rollout.success else 'no success'}"
        )
        plot_paths(files["paths"], task, split, agent_env, paths, title)
        expert_env.close()
        agent_env.close()
        seconds = time.perf_counter() - t0
        recorded = _recorded_return(source, task, seed, split, episode) if own_config else None
        atomic_write_json(
            files["json"],
            {
                "method": source.method.name,
                "method_spec": source.spec,
                "entry": source.entry,
                "task": task.env_id,
                "seed": seed,
                "split": split,
                "domain_task": task.domain_task(split),
                "episode": episode,
                "size": size,
                "fps": fps,
                "frames": len(frames),
                "panels": list(PANEL_TITLES),
                "panel_lengths": [len(p) for p in panels],
                "policy_return": rollout.episode_return,
                "policy_success": rollout.success,
                "recorded_return": recorded,
                "map_error_m": error,
                "bco": config.to_dict(),
                "setup_seconds": setup_seconds,
                "render_seconds": seconds,
                "files": {k: p.name for k, p in files.items() if k != "json"},
            },
        )
        rendered.append(RenderedSplit(split, files, len(frames), rollout.episode_return, recorded, error, seconds))
        if all(s in {r.split for r in rendered} for s in splits):
            break
    return rendered
