"""A task's tolerance profile: how exact must a map be for the imitation step to work here?

Self-demo (the agent's own hidden demos, imitated through the protocol's BCO step) under
controlled distortions of the kind an imperfect map produces:

* ``tempo-F``: every demo resampled to F times its length (a map that keeps a slower or faster
  expert's time course): positions interpolated, rates (velocity dims) divided by F so the demo
  stays self-consistent, goal dims held;
* ``noise-F``: Gaussian noise on every body dim, F times that dim's spread over the demos;
* ``single-demo``: the first demo repeated as many times as there are demos (one behaviour).

``as-is`` is self-demo itself. The profile answers, per task, whether a score near 0 says
"the map is wrong" or "this task tolerates no map that is not exact" (docs/tolerance.md).

Two more rows hand BCO no expert data at all, only the agent's *own proxy* demos of the matching
proxy task (proxy-j for inference-j): ``own-proxy`` as they are, ``own-proxy-rotated`` turned by
the arena's symmetry onto the inference task (``env.rotate_states``). They are the learning-free
references an interface over whole trajectories would make possible, and so measure whether
such an interface would leave a task any headroom.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from xdio_bench.envs.base import StateStructure
from xdio_bench.evaluation.bco import BCOConfig, bco, evaluate_policy, task_config
from xdio_bench.evaluation.problem import build_problem, dataset_keys
from xdio_bench.evaluation.protocol import inverse_model_for
from xdio_bench.evaluation.scoring import normalised_score
from xdio_bench.pace import retime
from xdio_bench.seeding import SALT_BEHAVIOURAL_CLONING, SALT_TOLERANCE_NOISE, seed_everything, stream
from xdio_bench.tasks import CrossDomainTask, get_task

DISTORTIONS = (
    "as-is",
    "tempo-0.65",
    "tempo-0.8",
    "tempo-1.25",
    "tempo-1.5",
    "noise-0.05",
    "noise-0.1",
    "noise-0.2",
    "single-demo",
    "own-proxy",
    "own-proxy-rotated",
)
_PATTERN = re.compile(r"^(as-is|single-demo|own-proxy|own-proxy-rotated|tempo-(\d+(\.\d+)?)|noise-(\d+(\.\d+)?))$")


class DistortionError(ValueError):
    """A distortion name that is not one of the forms above."""


class ProfileError(ValueError):
    """A tolerance profile file that a run cannot resume (unreadable, or of another setting)."""


def check_distortion(name: str) -> str:
    match = _PATTERN.match(name)
    if match is None:
        raise DistortionError(
            f"unknown distortion {name!r}; valid: as-is, single-demo, own-proxy, "
            f"own-proxy-rotated, tempo-F, noise-F "
            f"(e.g. {', '.join(DISTORTIONS)})"
        )
    tempo, noise = match.group(2), match.group(4)
    if (tempo is not None and not 0.1 <= float(tempo) <= 10.0) or (
        noise is not None and not 0.0 < float(noise) <= 10.0
    ):
        raise DistortionError(f"distortion {name!r}: factor out of range (tempo 0.1–10, noise above 0 up to 10)")
    return name


def distort(
    demos: list[np.ndarray], name: str, structure: StateStructure, rng: np.random.Generator
) -> list[np.ndarray]:
    """The demos as distortion ``name`` hands them to BCO (module docstring)."""
    check_distortion(name)
    if name.startswith("own-proxy"):
        raise DistortionError(f"{name} replaces the demos (own_proxy_demos), it does not distort them")
    demos = [np.asarray(d, dtype=np.float64) for d in demos]
    if name == "as-is":
        return demos
    if name == "single-demo":
        return [demos[0].copy() for _ in demos]
    kind, factor = name.split("-", 1)
    if kind == "tempo":
        return [retime(d, float(factor), structure) for d in demos]
    spread = np.concatenate(demos)[:, structure.body].std(0)
    out = []
    for d in demos:
        noisy = d.copy()
        noisy[:, structure.body] += rng.normal(0.0, 1.0, (len(d), len(spread))) * float(factor) * spread
        out.append(noisy)
    return out


def task_direction(kwargs) -> float | None:
    """The direction (rad) a domain task points in: its arc's centre, or its single goal's
    bearing from the base; None for a task with no one direction (the letter)."""
    if "arc_center_deg" in kwargs:
        return math.radians(float(kwargs["arc_center_deg"]))
    goals = kwargs.get("goals")
    if goals is not None and len(goals) == 1:
        return math.atan2(float(goals[0][1]), float(goals[0][0]))
    return None


def own_proxy_demos(task: CrossDomainTask, problem, split: str, rotated: bool, env) -> list[np.ndarray] | None:
    """The agent's own demos of proxy-j for inference-j (turned onto inference-j's direction
    when ``rotated``); None where the task has no matching proxy task to turn."""
    j = task.inference_splits.index(split)
    proxy = f"proxy-{j}"
    if proxy not in problem.agent_proxy:
        return None
    demos = [np.asarray(d, dtype=np.float64) for d in problem.agent_proxy[proxy]]
    if not rotated:
        return demos
    domain = task.domain("agent")
    start = task_direction(domain.tasks[task.domain_task(proxy)])
    end = task_direction(domain.tasks[task.domain_task(split)])
    if start is None or end is None:
        return None
    return [env.rotate_states(d, end - start) for d in demos]


def profile_dataset_keys(task: CrossDomainTask, seed: int) -> set[str]:
    """The files a profile's numbers come from: the agent's inference and proxy files (its
    ``dataset_hashes``). The expert's files are loaded with the problem but never used."""
    return {k for k in dataset_keys(task, seed, None) if k.startswith(f"{task.agent}/")}


def tolerance_profile(
    task: str | CrossDomainTask,
    *,
    seed: int = 0,
    distortions: Sequence[str] = DISTORTIONS,
    splits: Sequence[str] | None = None,
    config: BCOConfig | None = None,
    on_done=None,
) -> dict[str, Any]:
    """Score self-demo under each distortion on ``splits`` (default: every inference task).

    Returns ``{"task", "seed", "splits", "config", "distortions": {name: {split: {"returns",
    "successes", "progress"}}}, "dataset_hashes"}``: the episodes only, and the sha256 of the
    files they come from (:func:`profile_dataset_keys`); :func:`profile_rows` scores them. Each
    distortion's BC fits draw from a fresh generator with the protocol's seeding, so a distortion
    is scored the same alone or among others, and ``as-is`` reproduces self-demo's own run on
    these splits when ``splits`` starts at the first inference task.
    """
    task = get_task(task) if isinstance(task, str) else task
    splits = list(splits or task.inference_splits)
    for split in splits:
        if split not in task.inference_splits:
            raise ValueError(
                f"unknown inference split {split!r} for {task.env_id}; valid: {', '.join(task.inference_splits)}"
            )
    for name in distortions:
        check_distortion(name)
    config = config or task_config(task)
    seed_everything(seed)
    problem, hidden = build_problem(task, seed=seed)
    inverse = inverse_model_for(task, seed, config)
    structure = problem.agent_structure
    profile: dict[str, Any] = {
        "task": task.env_id,
        "seed": seed,
        "splits": splits,
        "config": config.to_dict(),
        "distortions": {},
        "dataset_hashes": {k: hidden.dataset_hashes[k] for k in sorted(profile_dataset_keys(task, seed))},
    }
    for name in distortions:
        rng = stream(seed, SALT_BEHAVIOURAL_CLONING)  # BC's own stream, as in the protocol
        noise = stream(seed, SALT_TOLERANCE_NOISE)
        rows = {}
        for split in task.inference_splits:
            if split not in splits:
                continue
            env = task.make(domain="agent", task=split)
            if name.startswith("own-proxy"):
                demos = own_proxy_demos(task, problem, split, name == "own-proxy-rotated", env)
                if demos is None:  # not applicable here (no proxy task of one direction to turn)
                    env.close()
                    continue
            else:
                demos = distort(hidden.agent_inference[split], name, structure, noise)
            policy, _ = bco(env, demos, inverse, structure.body, config, seed, rng)
            episodes = evaluate_policy(env, policy, config.eval_episodes, seed)
            rows[split] = {
                "returns": [e.episode_return for e in episodes],
                "successes": [e.success for e in episodes],
                "progress": [env.episode_progress(e.states) for e in episodes],
            }
            env.close()
            if on_done:
                on_done(name, split)
        profile["distortions"][name] = rows
    return profile


def resume_profile(
    target: Path, task: CrossDomainTask, seed: int, config: BCOConfig, splits: list[str] | None
) -> tuple[dict[str, Any], list[str] | None]:
    """The distortions a profile file ``target`` already holds, and its splits, where it is a
    profile of the same task, seed, configuration, splits and datasets (a run resumes there);
    ``({}, splits)`` where there is no file; ProfileError (one line, naming the file) where
    it is unreadable or of another setting."""
    if not target.exists():
        return {}, splits
    from xdio_bench._io import read_json
    from xdio_bench.data.store import installed_hashes

    try:
        held = read_json(target, strict=True)
    except (OSError, ValueError) as e:
        raise ProfileError(f"{target}: not a readable tolerance profile ({e}); pass another --out") from None
    if not isinstance(held, dict) or not isinstance(held.get("distortions"), dict):
        raise ProfileError(f"{target}: not a tolerance profile (no distortions); pass another --out")
    as_stored = json.loads(json.dumps(config.to_dict()))  # tuples read back as lists
    same = (held.get("task"), held.get("seed"), held.get("config")) == (task.env_id, seed, as_stored)
    if not same or (splits and held.get("splits") != list(splits)):
        raise ProfileError(f"{target}: holds a profile of another setting; pass another --out")
    installed = installed_hashes()
    if held.get("dataset_hashes") != {k: installed.get(k) for k in sorted(profile_dataset_keys(task, seed))}:
        raise ProfileError(
            f"{target}: was made on other datasets than this data root's (or before profiles "
            "recorded theirs); pass another --out"
        )
    return held["distortions"], held["splits"]


def profile_rows(profile: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per distortion: score, success and progress averaged over the profile's splits,
    the score recomputed from the returns and the package's reference returns."""
    from xdio_bench.data.store import load_references

    references = load_references()["tasks"][profile["task"]]
    rows = []
    for name, by_split in profile["distortions"].items():
        if not by_split:
            continue
        scores = [
            normalised_score(
                float(np.mean(r["returns"])),
                references[s]["random"]["mean_return"],
                references[s]["expert"]["mean_return"],
            )
            for s, r in by_split.items()
        ]
        rows.append(
            {
                "distortion": name,
                "score": float(np.mean(scores)),
                "success_rate": float(np.mean([np.mean(r["successes"]) for r in by_split.values()])),
                "progress": float(np.mean([np.mean(r["progress"]) for r in by_split.values()])),
            }
        )
    return rows
