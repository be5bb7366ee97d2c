"""Training the legged bodies' PPO experts (stable-baselines3): shaping, checkpoints, export, selection.

Training (:func:`train`) is SB3 PPO on :class:`TrainingEnv`, which spreads the starts wider than
the benchmark does (any angle, radius 1–6.5 m, and for the ants a yaw away from the goal) and
shapes the reward (progress per second, a small control cost, ±20 for success and falling; the
benchmark reward is not changed). The learning rate decays linearly to a tenth. Every
``checkpoint_every`` steps the run saves a resumable checkpoint under ``runs/<domain>/``
(``latest.safetensors``: the networks, Adam's moments and the normaliser's statistics; never
shipped) and, in the second half, exports the policy as a candidate that is scored on a short
evaluation; at the end the best candidates are evaluated in full and the best is installed as
``xdio_bench/experts/weights/<Domain>.safetensors`` with a JSON sidecar. Checkpoints and weights
are only tensors (safetensors) and JSON: nothing is unpickled.

Command line: ``xdio-bench experts train|snapshot|select DOMAIN`` (docs/experts_locomotion.md).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
import torch
from stable_baselines3.common.callbacks import BaseCallback
from torch import nn

from xdio_bench._io import atomic_write_json, read_json
from xdio_bench.experts.candidates import record_candidate, select
from xdio_bench.experts.checkpoints import (
    CHECKPOINT_FILE,
    checkpoint_policy_state,
    export_policy,
    load_checkpoint,
    read_checkpoint,
    save_checkpoint,
)
from xdio_bench.experts.locomotion import OBS_CLIP, features, policy_body
from xdio_bench.seeding import EXPERT_TRAINING_STRIDE
from xdio_bench.tasks import get_domain


@dataclass(frozen=True)
class RouteMix:
    """A route policy's training episodes: a share ``overshoot`` runs past the goal to a waypoint
    ``via`` m beyond it and back, a share ``behind`` starts ``behind_radius`` m past the goal
    (runs back from rest), the rest are the body's own runs to the goal."""

    overshoot: float
    behind: float
    via: tuple[float, float]
    behind_radius: tuple[float, float]


@dataclass(frozen=True)
class PolicyTraining:
    """How one PPO policy (``weights/<name>.safetensors``, named by a domain's ``ExpertSpec``) is
    trained: RL steps, the starts (radius in m; the share of starts with any yaw, the rest within
    0.3 rad of facing the goal), and for a route policy its episode mix. ``training_band``: the
    body's episodes also end at a fall of the training band (SHAPING's ``z_max``, ``up_min``)
    and pay its ``height`` term (the ants: the benchmark's band is a torso height and up-vector)."""

    total_steps: int
    radius: tuple[float, float]
    wide_yaw_prob: float
    training_band: bool
    routes: RouteMix | None = None


@dataclass(frozen=True)
class PPOSettings:
    """SB3 PPO's sizes and schedule (the learning rate decays linearly to ``lr_final_fraction``
    of itself), and when candidates are exported: from ``candidates_from`` of the run on (the
    learning rate has decayed; earlier policies are not worth the evaluation time)."""

    n_envs: int = 4
    n_steps: int = 1024
    batch_size: int = 256
    n_epochs: int = 10
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_range: float = 0.2
    ent_coef: float = 0.0
    learning_rate: float = 3e-4
    lr_final_fraction: float = 0.1
    net_arch: tuple[int, ...] = (256, 256)
    checkpoint_every: int = 100_000
    candidates_from: float = 0.5


# Per policy: docs/experts_locomotion.md gives why each setting is what it is.
TRAINING: dict[str, PolicyTraining] = {
    "Ant4": PolicyTraining(1_300_000, (1.0, 6.5), 0.5, training_band=True),
    "Ant6": PolicyTraining(1_800_000, (1.0, 6.5), 0.5, training_band=True),
    "HalfCheetah": PolicyTraining(400_000, (0.8, 7.0), 0.0, training_band=False),
    # HalfCheetah's policy on routes (M-A2C-v1's overshoots); it drives the cheetah wherever env.via is set
    "HalfCheetah-routes": PolicyTraining(
        1_200_000, (0.8, 7.0), 0.0, training_band=False, routes=RouteMix(0.6, 0.2, (1.5, 3.5), (0.8, 4.0))
    ),
}
PPO = PPOSettings()


# ``height`` charges, per step, each metre the torso rises above ``height_soft``: the ants' falls
# are mostly bounces out of the top of docs/specification.md §3's [0.2, 1.0] band while galloping, and the −20 of
# a fall alone did not teach them to keep low (0 disables it; see docs/experts_locomotion.md).
# ``z_max`` and ``up_min`` end a training episode as a fall inside the benchmark's band (torso
# above ``z_max``, or its up-vector's z below ``up_min``), which leaves the policy a margin
# (defaults: the benchmark's own 1.0 and 0.0).
SHAPING: dict[str, float] = {
    "success": 20.0,
    "fall": -20.0,
    "ctrl": 0.25,
    "height": 0.0,
    "height_soft": 0.85,
    "z_max": 1.0,
    "up_min": 0.0,
}


class TrainingEnv(gymnasium.Wrapper):
    """A benchmark env with ``training``'s starts, the expert's features (of kind ``observes``)
    and a shaped reward."""

    def __init__(
        self, env: gymnasium.Env, training: PolicyTraining, observes: str, shaping: dict[str, float] | None = None
    ):
        super().__init__(env)
        self.training, self.observes = training, observes
        self.routes = training.routes
        self.radius = training.radius
        self.wide_yaw_prob = float(training.wide_yaw_prob)
        self.shaping = {**SHAPING, **(shaping or {})}
        dim = self._features().shape[0]
        self.observation_space = gymnasium.spaces.Box(-np.inf, np.inf, (dim,), np.float64)

    def _features(self) -> np.ndarray:
        return features(self.env.unwrapped, self.observes)

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self.env.reset(seed=seed)
        rng = self.env.unwrapped.np_random
        if self.routes is not None:
            return self._reset_route(rng, self.routes)
        yaw = rng.uniform(-math.pi, math.pi) if rng.random() < self.wide_yaw_prob else rng.uniform(-0.3, 0.3)
        options = {"angle": rng.uniform(0, 2 * math.pi), "radius": rng.uniform(*self.radius), "yaw_offset": yaw}
        _, info = self.env.reset(options=options)
        return self._features(), info

    def _reset_route(self, rng: np.random.Generator, r: RouteMix):
        """A route policy's episode: an overshoot (a waypoint past the goal, on the cheetah's
        track), a start past the goal, or a v0 run (``self.routes`` gives the mix)."""
        body = self.env.unwrapped
        kind = rng.random()
        if kind < r.overshoot:
            body.via, body.via_tolerance = np.array([rng.uniform(*r.via)]), 1.0
            radius = rng.uniform(*self.radius)
        elif kind < r.overshoot + r.behind:
            body.via, radius = None, -rng.uniform(*r.behind_radius)
        else:
            body.via, radius = None, rng.uniform(*self.radius)
        _, info = self.env.reset(options={"angle": rng.uniform(0, 2 * math.pi), "radius": radius, "yaw_offset": 0.0})
        return self._features(), info

    def step(self, action):
        _, _, terminated, truncated, info = self.env.step(action)
        a = np.clip(action, -1.0, 1.0)
        k = self.shaping
        ant = self.env.unwrapped if self.training.training_band else None
        fallen = info["fallen"]
        z = float(ant.data.qpos[2]) if ant is not None else 0.0
        if ant is not None and not info["is_success"] and not fallen:
            if z > k["z_max"] or ant.up_z() < k["up_min"]:  # a fall of the training band only
                fallen = terminated = True
                truncated = False
        reward = (
            info["reward_progress"]
            - k["ctrl"] * float(np.mean(np.square(a)))
            + (k["success"] if info["is_success"] else 0.0)
            + (k["fall"] if fallen else 0.0)
        )
        if k["height"] and ant is not None:
            reward -= k["height"] * max(0.0, z - k["height_soft"])
        return self._features(), reward, terminated, truncated, info


# -- training --------------------------------------------------------------------------------
SHAPING_FILE = "shaping.json"  # a run's shaping overrides, kept beside its checkpoints


def _stored_shaping(out: Path) -> dict[str, float]:
    path = out / SHAPING_FILE
    return read_json(path) if path.exists() else {}


def run_shaping(out: Path) -> dict[str, float]:
    """The training-reward shaping a run in ``out`` uses now: the defaults and its overrides."""
    return {**SHAPING, **_stored_shaping(out)}


class _Every(BaseCallback):
    """Calls ``action`` each time the step count reaches the next multiple of ``n`` (counted from
    where a resumed run stands, not from 0 as SB3's EveryNTimesteps does)."""

    def __init__(self, n: int, action: Callable[[], None]):
        super().__init__()
        self.n, self.action = n, action

    def _init_callback(self) -> None:
        self.next_at = (self.model.num_timesteps // self.n + 1) * self.n

    def _on_step(self) -> bool:
        if self.model.num_timesteps >= self.next_at:
            self.action()
            self.next_at += self.n
        return True


def _ppo_model(policy: str, training: PolicyTraining, shaping: dict[str, float], seed: int) -> tuple[Any, Any]:
    """SB3 PPO and its VecNormalize over ``PPO.n_envs`` training envs of ``policy``'s body."""
    from stable_baselines3 import PPO as SB3PPO
    from stable_baselines3.common.utils import set_random_seed
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    body = get_domain(policy_body(policy)[0])

    def make_env(rank: int):
        def thunk():
            env = TrainingEnv(body.make(next(iter(body.tasks))), training, str(body.expert.features), shaping)
            env.reset(seed=seed * EXPERT_TRAINING_STRIDE + rank)
            return env

        return thunk

    def lr_schedule(progress_remaining: float) -> float:
        return PPO.learning_rate * (PPO.lr_final_fraction + (1.0 - PPO.lr_final_fraction) * progress_remaining)

    set_random_seed(seed)
    venv = VecNormalize(
        DummyVecEnv([make_env(i) for i in range(PPO.n_envs)]), norm_obs=True, norm_reward=True, clip_obs=OBS_CLIP,
        gamma=PPO.gamma,
    )  # fmt: skip
    model = SB3PPO(
        "MlpPolicy", venv, learning_rate=lr_schedule, n_steps=PPO.n_steps, batch_size=PPO.batch_size,
        n_epochs=PPO.n_epochs, gamma=PPO.gamma, gae_lambda=PPO.gae_lambda, clip_range=PPO.clip_range,
        ent_coef=PPO.ent_coef, seed=seed, device="cpu", verbose=0,
        policy_kwargs={"net_arch": {"pi": list(PPO.net_arch), "vf": list(PPO.net_arch)}, "activation_fn": nn.Tanh},
    )  # fmt: skip
    return model, venv


def train(
    policy: str,
    out_dir: str | Path | None = None,
    total_steps: int | None = None,
    resume: bool = True,
    seed: int = 0,
    quick_episodes: int = 5,
    final_candidates: int = 2,
    final_episodes: int = 100,
    install: bool = True,
    shaping: dict[str, float] | None = None,
    log=print,
) -> dict[str, Any]:
    """Train (or resume training) the PPO policy ``policy`` (a key of :data:`TRAINING`); return
    the chosen candidate's summary. Checkpoints and candidates live under ``out_dir`` (default
    ``runs/<policy>``); every ``PPO.checkpoint_every`` steps a checkpoint is saved and, in the
    run's second part, a candidate exported and quick-evaluated.

    ``shaping`` overrides entries of :data:`SHAPING` from now on (a fine-tuning stage); it is
    kept in ``out_dir/shaping.json`` so that resuming the stage without it keeps it."""
    if policy not in TRAINING:
        raise ValueError(f"no PPO policy {policy!r}; valid: {', '.join(TRAINING)}")
    torch.set_num_threads(1)
    training = TRAINING[policy]
    total_steps = int(total_steps or training.total_steps)
    out = Path(out_dir or Path("runs") / policy)
    (out / "candidates").mkdir(parents=True, exist_ok=True)
    if shaping:
        unknown = set(shaping) - set(SHAPING)
        if unknown:
            raise ValueError(f"unknown shaping keys {sorted(unknown)}; valid: {', '.join(SHAPING)}")
        atomic_write_json(out / SHAPING_FILE, {**_stored_shaping(out), **shaping})
    shaping = run_shaping(out)
    log(f"[{policy}] shaping {shaping}")
    model, venv = _ppo_model(policy, training, shaping, seed)
    ckpt = out / CHECKPOINT_FILE
    if resume and not ckpt.exists() and (out / "latest.zip").exists():
        raise ValueError(
            f"{out / 'latest.zip'}: a checkpoint of an older xdio_bench in SB3's pickling format, "
            "which this version does not load; pass --no-resume or another --out"
        )
    if resume and ckpt.exists():
        load_checkpoint(model, venv, ckpt)
        log(f"[{policy}] resumed at {model.num_timesteps} steps")
    meta = {"domain": policy, "seed": seed, "train_config": asdict(training), "ppo_config": asdict(PPO),
            "shaping": shaping, "total_steps": total_steps, "sb3_algo": "PPO"}  # fmt: skip
    started = (time.time(), model.num_timesteps)

    def checkpoint() -> None:
        steps = int(model.num_timesteps)
        log(f"[{policy}] {steps} steps, {(steps - started[1]) / (time.time() - started[0]):.0f} steps/s")
        save_checkpoint(model, venv, ckpt)
        if steps < PPO.candidates_from * total_steps:
            log(f"[{policy}] {steps} steps: checkpoint saved")
            return
        path = out / "candidates" / f"step_{steps:08d}.safetensors"
        export_policy(
            model.policy.state_dict(), venv.obs_rms.mean, venv.obs_rms.var, path, {**meta, "training_steps": steps}
        )
        t = time.time()
        score = record_candidate(out, path, policy, quick_episodes)
        log(
            f"[{policy}] {steps} steps: quick eval min {score[0]:.2f} mean {score[1]:.3f} "
            f"({time.time() - t:.0f} s) lr {model.lr_schedule(model._current_progress_remaining):.2e}"
        )

    remaining = total_steps - model.num_timesteps
    if remaining > 0:
        every = _Every(PPO.checkpoint_every, checkpoint)
        model.learn(remaining, callback=every, reset_num_timesteps=False)
        if model.num_timesteps % PPO.checkpoint_every:
            checkpoint()
    return select(policy, out, final_candidates, final_episodes, install, log)


def snapshot(policy: str, out_dir: str | Path | None = None, quick_episodes: int = 5, log=print) -> Path:
    """Export the latest resumable checkpoint of a run as a quick-evaluated candidate (for a run
    stopped before its candidates phase); :func:`select` can then install it."""
    out = Path(out_dir or Path("runs") / policy)
    tensors, header = read_checkpoint(out / CHECKPOINT_FILE)
    steps = int(header["num_timesteps"])
    path = out / "candidates" / f"step_{steps:08d}.safetensors"
    meta = {"domain": policy, "seed": int(header["seed"] or 0), "train_config": asdict(TRAINING[policy]),
            "ppo_config": asdict(PPO), "shaping": run_shaping(out), "sb3_algo": "PPO", "training_steps": steps,
            "note": "snapshot of an unfinished run"}  # fmt: skip
    export_policy(
        checkpoint_policy_state(tensors),
        tensors["vecnorm/obs_rms/mean"].numpy(),
        tensors["vecnorm/obs_rms/var"].numpy(),
        path,
        meta,
    )
    score = record_candidate(out, path, policy, quick_episodes)
    log(f"[{policy}] snapshot {path.name}: quick eval min {score[0]:.2f} mean {score[1]:.3f}")
    return path


def parse_shaping(items: list[str]) -> dict[str, float]:
    """``["fall=-50", "height=10"]`` -> ``{"fall": -50.0, "height": 10.0}`` (the keys of :data:`SHAPING`)."""
    shaping = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"--shaping {item!r}: expected KEY=VALUE")
        if key not in SHAPING:
            raise ValueError(f"--shaping {key!r}: unknown key; valid: {', '.join(SHAPING)}")
        shaping[key] = float(value)
    return shaping
