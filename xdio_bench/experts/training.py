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

import json
import math
import shutil
import time
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
import torch
from torch import nn

from xdio_bench._io import atomic_write_bytes, atomic_write_json, read_json, sha256_bytes, sha256_file
from xdio_bench.envs.locomotion import AntEnv
from xdio_bench.experts.base import DEMO_NOISE_STD
from xdio_bench.experts import evaluate_expert
from xdio_bench.experts.locomotion import (
    FEATURES_VERSION,
    OBS_CLIP,
    OBS_EPS,
    PolicyNet,
    features,
    load_expert,
    shipped_weights,
    weights_path,
)
from xdio_bench.seeding import EXPERT_EVALUATION_SEED, EXPERT_SELECTION_SEED, EXPERT_TRAINING_STRIDE

# Per-domain training settings: starts, shaping, PPO sizes.
TRAIN_CONFIG: dict[str, dict[str, Any]] = {
    "Ant4": {"total_steps": 1_300_000, "radius": (1.0, 6.5), "wide_yaw_prob": 0.5},
    "Ant6": {"total_steps": 1_800_000, "radius": (1.0, 6.5), "wide_yaw_prob": 0.5},
    "HalfCheetah": {"total_steps": 400_000, "radius": (0.8, 7.0), "wide_yaw_prob": 0.0},
    # HalfCheetah's policy on routes (M-A2C-v1's overshoots): of the training episodes 60 % run
    # past the goal to a waypoint 1.5-3.5 m beyond it and back, 20 % start 0.8-4 m past the goal
    # (run back from rest), 20 % are the v0 runs; it drives the cheetah wherever env.via is set.
    "HalfCheetah-routes": {"total_steps": 1_200_000, "radius": (0.8, 7.0), "wide_yaw_prob": 0.0,
                           "body": "HalfCheetah", "overshoot": 0.6, "behind": 0.2,
                           "via": (1.5, 3.5), "behind_radius": (0.8, 4.0)},
}
PPO_CONFIG: dict[str, Any] = {
    "n_envs": 4, "n_steps": 1024, "batch_size": 256, "n_epochs": 10, "gamma": 0.99,
    "gae_lambda": 0.95, "clip_range": 0.2, "ent_coef": 0.0, "learning_rate": 3e-4,
    "lr_final_fraction": 0.1, "net_arch": [256, 256], "checkpoint_every": 100_000,
    # candidates are exported and quick-evaluated only in the second half of training (the
    # learning rate has decayed; earlier policies are not worth the evaluation time)
    "candidates_from": 0.5,
}
# ``height`` charges, per step, each metre the torso rises above ``height_soft``: the ants' falls
# are mostly bounces out of the top of docs/specification.md §3's [0.2, 1.0] band while galloping, and the −20 of
# a fall alone did not teach them to keep low (0 disables it; see docs/experts_locomotion.md).
# ``z_max`` and ``up_min`` end a training episode as a fall inside the benchmark's band (torso
# above ``z_max``, or its up-vector's z below ``up_min``), which leaves the policy a margin
# (defaults: the benchmark's own 1.0 and 0.0).
SHAPING: dict[str, float] = {"success": 20.0, "fall": -20.0, "ctrl": 0.25, "height": 0.0, "height_soft": 0.85,
                             "z_max": 1.0, "up_min": 0.0}



class TrainingEnv(gymnasium.Wrapper):
    """A benchmark env with wider starts, the expert's features and a shaped reward."""

    def __init__(self, env: gymnasium.Env, radius: tuple[float, float], wide_yaw_prob: float,
                 shaping: dict[str, float] | None = None, routes: dict[str, Any] | None = None):
        super().__init__(env)
        self.routes = routes  # a route policy's episode mix (TRAIN_CONFIG's "HalfCheetah-routes")
        self.radius = radius
        self.wide_yaw_prob = float(wide_yaw_prob)
        self.shaping = {**SHAPING, **(shaping or {})}
        dim = features(env.unwrapped).shape[0]
        self.observation_space = gymnasium.spaces.Box(-np.inf, np.inf, (dim,), np.float64)

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self.env.reset(seed=seed)
        rng = self.env.unwrapped.np_random
        if self.routes is not None:
            return self._reset_route(rng)
        yaw = rng.uniform(-math.pi, math.pi) if rng.random() < self.wide_yaw_prob else rng.uniform(-0.3, 0.3)
        options = {"angle": rng.uniform(0, 2 * math.pi), "radius": rng.uniform(*self.radius),
                   "yaw_offset": yaw}
        _, info = self.env.reset(options=options)
        return features(self.env.unwrapped), info

    def _reset_route(self, rng: np.random.Generator):
        """A route policy's episode: an overshoot (a waypoint past the goal, on the cheetah's
        track), a start past the goal, or a v0 run (``self.routes`` gives the mix)."""
        body, r = self.env.unwrapped, self.routes
        kind = rng.random()
        if kind < r["overshoot"]:
            body.via, body.via_tolerance = np.array([rng.uniform(*r["via"])]), 1.0
            radius = rng.uniform(*self.radius)
        elif kind < r["overshoot"] + r["behind"]:
            body.via, radius = None, -rng.uniform(*r["behind_radius"])
        else:
            body.via, radius = None, rng.uniform(*self.radius)
        _, info = self.env.reset(options={"angle": rng.uniform(0, 2 * math.pi), "radius": radius,
                                          "yaw_offset": 0.0})
        return features(body), info

    def step(self, action):
        _, _, terminated, truncated, info = self.env.step(action)
        a = np.clip(action, -1.0, 1.0)
        k = self.shaping
        ant = self.env.unwrapped if isinstance(self.env.unwrapped, AntEnv) else None
        fallen = info["fallen"]
        z = float(ant.data.qpos[2]) if ant is not None else 0.0
        if ant is not None and not info["is_success"] and not fallen:
            if z > k["z_max"] or ant.up_z() < k["up_min"]:  # a fall of the training band only
                fallen = terminated = True
                truncated = False
        reward = (info["reward_progress"] - k["ctrl"] * float(np.mean(np.square(a)))
                  + (k["success"] if info["is_success"] else 0.0)
                  + (k["fall"] if fallen else 0.0))
        if k["height"] and ant is not None:
            reward -= k["height"] * max(0.0, z - k["height_soft"])
        return features(self.env.unwrapped), reward, terminated, truncated, info



# -- export ---------------------------------------------------------------------------------
def export_policy(policy_state: dict[str, torch.Tensor], obs_mean: np.ndarray, obs_var: np.ndarray,
                  path: Path, meta: dict[str, Any]) -> None:
    """Write the actor of an SB3 PPO policy (its ``state_dict``) and the observation statistics
    as safetensors, with ``meta`` (config, steps, seed) in a JSON sidecar beside it."""
    from safetensors.torch import save

    # SB3's actor: Linear/Tanh pairs under mlp_extractor.policy_net.<index>, then action_net;
    # the exported net's hidden sizes are read off those weights, so it matches whatever trained.
    indices = sorted({int(k.split(".")[2]) for k in policy_state if k.startswith("mlp_extractor.policy_net.")})
    sources = [f"mlp_extractor.policy_net.{i}" for i in indices] + ["action_net"]
    hidden = [int(policy_state[f"{src}.weight"].shape[0]) for src in sources[:-1]]
    in_dim, out_dim = int(len(obs_mean)), int(policy_state["action_net.weight"].shape[0])
    net = PolicyNet(in_dim, out_dim, hidden)
    ours = [m for m in net.pi if isinstance(m, nn.Linear)] + [net.action]
    with torch.no_grad():
        for src, dst in zip(sources, ours):
            dst.weight.copy_(policy_state[f"{src}.weight"])
            dst.bias.copy_(policy_state[f"{src}.bias"])
        net.obs_mean.copy_(torch.as_tensor(obs_mean))
        net.obs_var.copy_(torch.as_tensor(obs_var))
    path.parent.mkdir(parents=True, exist_ok=True)
    tensors = {k: v.detach().clone().contiguous() for k, v in net.state_dict().items()}
    payload = save(tensors)
    digest = sha256_bytes(payload)
    atomic_write_bytes(path, payload)
    atomic_write_json(path.with_suffix(".json"), {
        **meta, "sha256": digest, "in_dim": in_dim, "out_dim": out_dim, "hidden": hidden, "activation": "tanh",
        "obs_clip": OBS_CLIP, "obs_eps": OBS_EPS, "features_version": FEATURES_VERSION,
    })


# -- resumable training checkpoints ------------------------------------------------------------
CHECKPOINT_FILE = "latest.safetensors"
CHECKPOINT_FORMAT = 1
_CHECKPOINT_KEY = "xdio_bench_checkpoint"


def save_checkpoint(model: Any, venv: Any, path: Path) -> None:
    """Write a resumable PPO checkpoint as one safetensors file: the policy and value networks,
    Adam's moments and the VecNormalize statistics as tensors; the step count, seed and Adam's
    settings as JSON in the file's header. Written to a temporary file and renamed, so a run
    killed mid-write keeps its previous checkpoint.

    SB3's ``PPO.save`` and ``VecNormalize.save`` pickle parts of what they store (spaces,
    schedules, the wrapper itself) and loading them unpickles; the project never unpickles."""
    from safetensors.torch import save

    tensors = {f"policy/{k}": v for k, v in model.policy.state_dict().items()}
    optim = model.policy.optimizer.state_dict()
    for index, state in optim["state"].items():
        for name, value in state.items():
            tensors[f"optim/{index}/{name}"] = torch.as_tensor(value)
    for name in ("obs_rms", "ret_rms"):
        rms = getattr(venv, name)
        tensors[f"vecnorm/{name}/mean"] = torch.as_tensor(np.asarray(rms.mean, dtype=np.float64))
        tensors[f"vecnorm/{name}/var"] = torch.as_tensor(np.asarray(rms.var, dtype=np.float64))
    tensors["vecnorm/returns"] = torch.as_tensor(np.asarray(venv.returns, dtype=np.float64))
    header = {"format": CHECKPOINT_FORMAT, "num_timesteps": int(model.num_timesteps), "seed": model.seed,
              "param_groups": optim["param_groups"],
              "obs_count": float(venv.obs_rms.count), "ret_count": float(venv.ret_rms.count)}
    atomic_write_bytes(path, save({k: v.detach().clone().contiguous() for k, v in tensors.items()},
                                  metadata={_CHECKPOINT_KEY: json.dumps(header)}))


def read_checkpoint(path: Path) -> tuple[dict[str, torch.Tensor], dict[str, Any]]:
    """The tensors and header of a checkpoint written by :func:`save_checkpoint`."""
    from safetensors import SafetensorError, safe_open

    try:
        with safe_open(str(path), framework="pt") as f:
            header = json.loads((f.metadata() or {}).get(_CHECKPOINT_KEY, "null"))
            tensors = {k: f.get_tensor(k) for k in f.keys()}
    except (SafetensorError, OSError, ValueError) as err:
        raise ValueError(f"{path}: not a readable training checkpoint ({err})") from None
    if not isinstance(header, dict) or header.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"{path}: not a training checkpoint of format {CHECKPOINT_FORMAT}")
    return tensors, header


def checkpoint_policy_state(tensors: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """The SB3 policy ``state_dict`` inside a checkpoint's tensors (their ``policy/`` entries)."""
    return {k[len("policy/"):]: v for k, v in tensors.items() if k.startswith("policy/")}


def load_checkpoint(model: Any, venv: Any, path: Path) -> None:
    """Restore ``model`` (a freshly built PPO of the same configuration) and its VecNormalize
    ``venv`` from :func:`save_checkpoint`'s file."""
    tensors, header = read_checkpoint(path)
    model.policy.load_state_dict(checkpoint_policy_state(tensors))
    state: dict[int, dict[str, torch.Tensor]] = {}
    for key, value in tensors.items():
        if key.startswith("optim/"):
            _, index, name = key.split("/")
            state.setdefault(int(index), {})[name] = value
    model.policy.optimizer.load_state_dict({"state": state, "param_groups": header["param_groups"]})
    for name in ("obs_rms", "ret_rms"):
        rms = getattr(venv, name)
        rms.mean = tensors[f"vecnorm/{name}/mean"].numpy().copy()
        rms.var = tensors[f"vecnorm/{name}/var"].numpy().copy()
        rms.count = header[f"{name.split('_')[0]}_count"]
    venv.returns = tensors["vecnorm/returns"].numpy().copy()
    model.num_timesteps = int(header["num_timesteps"])



# -- training --------------------------------------------------------------------------------
def _evaluate_candidate(path: Path, domain: str, n_episodes: int, seed_base: int) -> dict[str, dict[str, float]]:
    """The per-task table of the policy in ``path`` as ``domain``'s noisy demonstrator (through
    its safety filter), on episodes ``seed_base + i``; a route policy (``body`` in its config)
    as its body's policy on routes, on the body's route tasks."""
    from xdio_bench.tasks import get_domain

    body = TRAIN_CONFIG[domain].get("body")
    if body is None:  # a body's own policy: on the tasks without a waypoint, which it was trained for
        arcs = [t for t, kw in get_domain(domain).tasks.items() if kw.get("via") is None]
        return evaluate_expert(domain, n_episodes, tasks=arcs, expert=load_expert(path, domain, DEMO_NOISE_STD),
                               seed_base=seed_base)
    routes = [t for t, kw in get_domain(body).tasks.items() if kw.get("via") is not None]
    expert = load_expert(shipped_weights(body), body, DEMO_NOISE_STD, route_path=path)
    return evaluate_expert(body, n_episodes, tasks=routes, expert=expert, seed_base=seed_base)


def _score(table: dict[str, dict[str, float]]) -> tuple[float, float]:
    """Rank candidates: worst-task success first, then mean success."""
    rates = [v["success_rate"] for v in table.values()]
    return (min(rates), float(np.mean(rates)))


SHAPING_FILE = "shaping.json"  # a run's shaping overrides, kept beside its checkpoints


def _stored_shaping(out: Path) -> dict[str, float]:
    path = out / SHAPING_FILE
    return read_json(path) if path.exists() else {}


def run_shaping(out: Path) -> dict[str, float]:
    """The training-reward shaping a run in ``out`` uses now: the defaults and its overrides."""
    return {**SHAPING, **_stored_shaping(out)}


def train(domain: str, out_dir: str | Path | None = None, total_steps: int | None = None,
          resume: bool = True, seed: int = 0, quick_episodes: int = 5, final_candidates: int = 2,
          final_episodes: int = 100, install: bool = True, shaping: dict[str, float] | None = None,
          log=print) -> dict[str, Any]:
    """Train (or resume training) the PPO expert of ``domain``; return the chosen candidate's
    summary. Checkpoints and candidates live under ``out_dir`` (default ``runs/<domain>``).

    ``shaping`` overrides entries of :data:`SHAPING` from now on (a fine-tuning stage); it is
    kept in ``out_dir/shaping.json`` so that resuming the stage without it keeps it."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.utils import set_random_seed
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from xdio_bench.tasks import get_domain

    torch.set_num_threads(1)
    cfg = {**TRAIN_CONFIG[domain]}
    total_steps = int(total_steps or cfg["total_steps"])
    out = Path(out_dir or Path("runs") / domain)
    cand_dir = out / "candidates"
    cand_dir.mkdir(parents=True, exist_ok=True)
    ppo = PPO_CONFIG
    spec = get_domain(cfg.get("body", domain))
    if shaping:
        unknown = set(shaping) - set(SHAPING)
        if unknown:
            raise ValueError(f"unknown shaping keys {sorted(unknown)}; valid: {', '.join(SHAPING)}")
        atomic_write_json(out / SHAPING_FILE, {**_stored_shaping(out), **shaping})
    shaping = run_shaping(out)
    log(f"[{domain}] shaping {shaping}")

    def make_env(rank: int):
        def thunk():
            env = TrainingEnv(spec.make(next(iter(spec.tasks))), cfg["radius"], cfg["wide_yaw_prob"], shaping,
                              cfg if "body" in cfg else None)
            env.reset(seed=seed * EXPERT_TRAINING_STRIDE + rank)
            return env
        return thunk

    lr0, lr_frac = ppo["learning_rate"], ppo["lr_final_fraction"]

    def lr_schedule(progress_remaining: float) -> float:
        return lr0 * (lr_frac + (1.0 - lr_frac) * progress_remaining)

    set_random_seed(seed)
    venv = VecNormalize(DummyVecEnv([make_env(i) for i in range(ppo["n_envs"])]), norm_obs=True,
                        norm_reward=True, clip_obs=OBS_CLIP, gamma=ppo["gamma"])
    model = PPO("MlpPolicy", venv, learning_rate=lr_schedule, n_steps=ppo["n_steps"],
                batch_size=ppo["batch_size"], n_epochs=ppo["n_epochs"], gamma=ppo["gamma"],
                gae_lambda=ppo["gae_lambda"], clip_range=ppo["clip_range"], ent_coef=ppo["ent_coef"],
                policy_kwargs={"net_arch": {"pi": ppo["net_arch"], "vf": ppo["net_arch"]},
                               "activation_fn": nn.Tanh},
                seed=seed, device="cpu", verbose=0)
    ckpt = out / CHECKPOINT_FILE
    if resume and not ckpt.exists() and (out / "latest.zip").exists():
        raise ValueError(f"{out / 'latest.zip'}: a checkpoint of an older xdio_bench in SB3's pickling format, "
                         "which this version does not load; pass --no-resume or another --out")
    if resume and ckpt.exists():
        load_checkpoint(model, venv, ckpt)
        log(f"[{domain}] resumed at {model.num_timesteps} steps")
    meta = {"domain": domain, "seed": seed, "train_config": cfg, "ppo_config": ppo, "shaping": shaping,
            "total_steps": total_steps, "sb3_algo": "PPO"}
    evals_path = out / "evals.jsonl"

    def checkpoint() -> None:
        steps = int(model.num_timesteps)
        save_checkpoint(model, venv, ckpt)
        if steps < ppo["candidates_from"] * total_steps:
            log(f"[{domain}] {steps} steps: checkpoint saved")
            return
        path = cand_dir / f"step_{steps:08d}.safetensors"
        export_policy(model.policy.state_dict(), venv.obs_rms.mean, venv.obs_rms.var, path,
                      {**meta, "training_steps": steps})
        t = time.time()
        table = _evaluate_candidate(path, domain, quick_episodes, EXPERT_SELECTION_SEED)
        score = _score(table)
        with open(evals_path, "a") as f:
            f.write(json.dumps({"steps": steps, "path": path.name, "min_success": score[0],
                                "mean_success": score[1], "per_task": {k: v["success_rate"] for k, v in table.items()}}) + "\n")
        log(f"[{domain}] {steps} steps: quick eval min {score[0]:.2f} mean {score[1]:.3f} "
            f"({time.time() - t:.0f} s) lr {model.lr_schedule(model._current_progress_remaining):.2e}")

    class Periodic(BaseCallback):
        def __init__(self):
            super().__init__()
            self.next_at = (model.num_timesteps // ppo["checkpoint_every"] + 1) * ppo["checkpoint_every"]
            self.t0, self.n0 = time.time(), model.num_timesteps

        def _on_step(self) -> bool:
            if self.model.num_timesteps >= self.next_at:
                rate = (self.model.num_timesteps - self.n0) / (time.time() - self.t0)
                log(f"[{domain}] {self.model.num_timesteps} steps, {rate:.0f} steps/s")
                checkpoint()
                self.next_at += ppo["checkpoint_every"]
            return True

    remaining = total_steps - model.num_timesteps
    if remaining > 0:
        model.learn(remaining, callback=Periodic(), reset_num_timesteps=False)
        if model.num_timesteps % ppo["checkpoint_every"]:
            checkpoint()
    return select(domain, out, final_candidates, final_episodes, install, log)


def snapshot(domain: str, out_dir: str | Path | None = None, quick_episodes: int = 5, log=print) -> Path:
    """Export the latest resumable checkpoint of a run as a quick-evaluated candidate (for a run
    stopped before its candidates phase); :func:`select` can then install it."""
    out = Path(out_dir or Path("runs") / domain)
    tensors, header = read_checkpoint(out / CHECKPOINT_FILE)
    steps = int(header["num_timesteps"])
    path = out / "candidates" / f"step_{steps:08d}.safetensors"
    meta = {"domain": domain, "seed": int(header["seed"] or 0), "train_config": TRAIN_CONFIG[domain],
            "ppo_config": PPO_CONFIG, "shaping": run_shaping(out), "sb3_algo": "PPO", "training_steps": steps,
            "note": "snapshot of an unfinished run"}
    export_policy(checkpoint_policy_state(tensors), tensors["vecnorm/obs_rms/mean"].numpy(),
                  tensors["vecnorm/obs_rms/var"].numpy(), path, meta)
    table = _evaluate_candidate(path, domain, quick_episodes, EXPERT_SELECTION_SEED)
    score = _score(table)
    with open(out / "evals.jsonl", "a") as f:
        f.write(json.dumps({"steps": steps, "path": path.name, "min_success": score[0], "mean_success": score[1],
                            "per_task": {k: v["success_rate"] for k, v in table.items()}}) + "\n")
    log(f"[{domain}] snapshot {path.name}: quick eval min {score[0]:.2f} mean {score[1]:.3f}")
    return path


def select(domain: str, out_dir: str | Path | None = None, n_candidates: int = 2, n_episodes: int = 100,
           install: bool = True, log=print) -> dict[str, Any]:
    """Evaluate the best ``n_candidates`` by quick score in full (on the selection seeds,
    ``EXPERT_SELECTION_SEED + i``); evaluate the winner on the bar's seeds and install it in weights/."""
    out = Path(out_dir or Path("runs") / domain)
    rows = [json.loads(line) for line in open(out / "evals.jsonl")]
    rows.sort(key=lambda r: (r["min_success"], r["mean_success"], r["steps"]), reverse=True)
    seen, best = set(), None
    for row in rows:
        if row["path"] in seen or len(seen) >= n_candidates:
            continue
        seen.add(row["path"])
        path = out / "candidates" / row["path"]
        table = _evaluate_candidate(path, domain, n_episodes, EXPERT_SELECTION_SEED)
        score = _score(table)
        log(f"[{domain}] full eval {row['path']}: min {score[0]:.2f} mean {score[1]:.3f}")
        if best is None or score > best[0]:
            best = (score, path, table)
    assert best is not None
    score, path, selection_table = best
    table = _evaluate_candidate(path, domain, n_episodes, EXPERT_EVALUATION_SEED)  # the bar's seeds, untouched by the selection
    bar = _score(table)
    log(f"[{domain}] {path.name} on the bar's seeds: min {bar[0]:.2f} mean {bar[1]:.3f}")
    summary = {"candidate": path.name, "min_success": bar[0], "mean_success": bar[1], "per_task": table,
               "selection": {"seed": EXPERT_SELECTION_SEED, "min_success": score[0], "mean_success": score[1],
                             "per_task": selection_table}}
    atomic_write_json(out / "selected.json", summary)
    if install:
        weights_path(domain).parent.mkdir(parents=True, exist_ok=True)
        meta = read_json(path.with_suffix(".json"))
        meta["sha256"] = sha256_file(path)
        meta["evaluation"] = {"n_episodes": n_episodes, "noise_std": DEMO_NOISE_STD, "seed": EXPERT_EVALUATION_SEED,
                              "per_task": table}
        shutil.copyfile(path, weights_path(domain))
        atomic_write_json(weights_path(domain).with_suffix(".json"), meta)
        log(f"[{domain}] installed {path.name} -> {weights_path(domain)}")
    return summary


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


def train_expert(domain: str, **kw: Any) -> dict[str, Any]:
    """CLI hook: train (resuming by default) the PPO expert of ``domain``; see :func:`train`."""
    if domain not in TRAIN_CONFIG:
        raise ValueError(f"no PPO expert for domain {domain!r}; valid: {', '.join(TRAIN_CONFIG)}")
    return train(domain, **kw)
