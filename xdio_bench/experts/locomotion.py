"""PPO experts for the legged bodies (Ant4, Ant6, HalfCheetah): training, export, evaluation.

One goal-conditioned policy per domain solves all 8 arcs. It does not observe the §2 state but
egocentric features computed from the physics (:func:`features`; SPEC §4 lets an expert observe
whatever helps): for the ants the goal's direction in the torso's heading frame and its
distance, the torso's height, gravity, linear and angular velocity in the torso frame, and the
joint angles and velocities; for the cheetah its distance ahead to the goal and its state without
rootx. Those features are the same on every arc, which is what lets one policy serve them all.

Training (:func:`train`) is stable-baselines3 PPO on :class:`TrainingEnv`, which spreads the
starts wider than the benchmark does (any angle, radius 1–6.5 m, and for the ants a yaw away from
the goal) and shapes the reward (progress per second, a small control cost, ±20 for success and
falling; the benchmark reward is not changed). The learning rate decays linearly to a tenth.
Every ``checkpoint_every`` steps the run saves a resumable checkpoint under ``runs/<domain>/``
(``latest.safetensors``: the networks, Adam's moments and the normaliser's statistics; never
shipped) and exports the policy as a candidate safetensors file that is scored on a short
evaluation; at the end the best candidates are evaluated in full and the best is copied to
``xdio_bench/experts/weights/<Domain>.safetensors`` with a JSON sidecar. Checkpoints and weights
are only tensors (safetensors) and JSON: nothing is unpickled.

Ant6's expert is its policy behind a :class:`SafetyFilter` (``SAFETY_FILTERS``): a look-ahead on
the physics that damps the action before a predicted fall, without which the policy misses
SPEC §4's bar on one task (docs/experts_locomotion.md).

Command line (one training at a time)::

    python -m xdio_bench.experts.locomotion train Ant4 --steps 2000000
    python -m xdio_bench.experts.locomotion evaluate Ant4 --episodes 100
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import shutil
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
import torch
from torch import nn

from xdio_bench._io import atomic_write_json, read_json
from xdio_bench.envs.locomotion import AntEnv, HalfCheetahEnv, torso_up_z
from xdio_bench.experts import DEMO_NOISE_STD

WEIGHTS_DIR = Path(__file__).parent / "weights"
FEATURES_VERSION = 1
EVAL_SEED = 2_000_000  # evaluation episode i of every task is reset with seed EVAL_SEED + i
# Candidates are ranked on other seeds than the bar's, so that the reported bar is not biased
# by the selection (a candidate chosen on the bar's own episodes looks a few points too good).
SELECT_SEED = 3_000_000
OBS_CLIP = 10.0
OBS_EPS = 1e-8

# Per-domain training settings: starts, shaping, PPO sizes.
TRAIN_CONFIG: dict[str, dict[str, Any]] = {
    "Ant4": {"total_steps": 1_300_000, "radius": (1.0, 6.5), "wide_yaw_prob": 0.5},
    "Ant6": {"total_steps": 1_800_000, "radius": (1.0, 6.5), "wide_yaw_prob": 0.5},
    "HalfCheetah": {"total_steps": 400_000, "radius": (0.8, 7.0), "wide_yaw_prob": 0.0},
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
# are mostly bounces out of the top of SPEC §3's [0.2, 1.0] band while galloping, and the −20 of
# a fall alone did not teach them to keep low (0 disables it; see docs/experts_locomotion.md).
# ``z_max`` and ``up_min`` end a training episode as a fall inside the benchmark's band (torso
# above ``z_max``, or its up-vector's z below ``up_min``), which leaves the policy a margin
# (defaults: the benchmark's own 1.0 and 0.0).
SHAPING: dict[str, float] = {"success": 20.0, "fall": -20.0, "ctrl": 0.25, "height": 0.0, "height_soft": 0.85,
                             "z_max": 1.0, "up_min": 0.0}


# -- what the expert observes ----------------------------------------------------------------
def features(env: Any) -> np.ndarray:
    """The expert's egocentric observation of the unwrapped locomotion ``env``."""
    if isinstance(env, AntEnv):
        return ant_features(env.data, env.goal)
    if isinstance(env, HalfCheetahEnv):
        data = env.data
        ahead = float(np.clip(-data.qpos[0], -2.0, 7.0))
        return np.concatenate([data.qpos[1:], data.qvel, [ahead]])
    raise TypeError(f"no expert features for {type(env).__name__}")


def ant_features(data: Any, goal: np.ndarray) -> np.ndarray:
    """:func:`features` of an ant from its ``MjData`` and goal (the safety filter's look-ahead
    runs on a scratch ``MjData``, not on an env)."""
    rot = data.xmat[1].reshape(3, 3)  # torso frame -> world
    w, x, y, z = data.qpos[3:7]
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    dx, dy = goal - data.qpos[:2]
    c, s = math.cos(yaw), math.sin(yaw)
    gx, gy = c * dx + s * dy, -s * dx + c * dy  # the goal in the heading frame
    d = math.hypot(gx, gy)
    return np.concatenate([
        [data.qpos[2]], -rot[2], rot.T @ data.qvel[:3], data.qvel[3:6],
        data.qpos[7:], data.qvel[6:], [gx / max(d, 1e-6), gy / max(d, 1e-6), min(d, 6.0)],
    ])


class TrainingEnv(gymnasium.Wrapper):
    """A benchmark env with wider starts, the expert's features and a shaped reward."""

    def __init__(self, env: gymnasium.Env, radius: tuple[float, float], wide_yaw_prob: float,
                 shaping: dict[str, float] | None = None):
        super().__init__(env)
        self.radius = radius
        self.wide_yaw_prob = float(wide_yaw_prob)
        self.shaping = {**SHAPING, **(shaping or {})}
        dim = features(env.unwrapped).shape[0]
        self.observation_space = gymnasium.spaces.Box(-np.inf, np.inf, (dim,), np.float64)

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self.env.reset(seed=seed)
        rng = self.env.unwrapped.np_random
        yaw = rng.uniform(-math.pi, math.pi) if rng.random() < self.wide_yaw_prob else rng.uniform(-0.3, 0.3)
        options = {"angle": rng.uniform(0, 2 * math.pi), "radius": rng.uniform(*self.radius),
                   "yaw_offset": yaw}
        _, info = self.env.reset(options=options)
        return features(self.env.unwrapped), info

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


# -- the exported policy ---------------------------------------------------------------------
class PolicyNet(nn.Module):
    """The deterministic actor of a PPO policy: normalise, MLP (tanh), action mean."""

    def __init__(self, in_dim: int, out_dim: int, hidden: list[int]):
        super().__init__()
        layers: list[nn.Module] = []
        last = in_dim
        for h in hidden:
            layers += [nn.Linear(last, h), nn.Tanh()]
            last = h
        self.pi = nn.Sequential(*layers)
        self.action = nn.Linear(last, out_dim)
        self.register_buffer("obs_mean", torch.zeros(in_dim, dtype=torch.float64))
        self.register_buffer("obs_var", torch.ones(in_dim, dtype=torch.float64))

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.action(self.pi(obs))

    def act(self, feats: np.ndarray) -> np.ndarray:
        """The action mean for one feature vector. Runs the module's weights through numpy
        (float32): a single-sample torch call costs milliseconds when its thread pool contends
        for the CPUs, and the datasets are generated one step at a time."""
        if getattr(self, "_np", None) is None:
            self.cache_numpy()
        layers, mean, std = self._np
        z = np.clip((feats - mean) / std, -OBS_CLIP, OBS_CLIP).astype(np.float32)
        for i, (w, b) in enumerate(layers):
            z = w @ z + b
            if i < len(layers) - 1:
                z = np.tanh(z)
        return z.astype(np.float64)

    def cache_numpy(self) -> None:
        linears = [m for m in self.pi if isinstance(m, nn.Linear)] + [self.action]
        layers = [(m.weight.detach().numpy().copy(), m.bias.detach().numpy().copy()) for m in linears]
        self._np = (layers, self.obs_mean.numpy().copy(), np.sqrt(self.obs_var.numpy() + OBS_EPS))


def export_policy(policy_state: dict[str, torch.Tensor], obs_mean: np.ndarray, obs_var: np.ndarray,
                  path: Path, meta: dict[str, Any]) -> None:
    """Write the actor of an SB3 PPO policy (its ``state_dict``) and the observation statistics
    as safetensors, with ``meta`` (config, steps, seed) in a JSON sidecar beside it."""
    from safetensors.torch import save_file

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
    tmp = path.with_suffix(".tmp")
    save_file(tensors, str(tmp))
    digest = hashlib.sha256(tmp.read_bytes()).hexdigest()
    tmp.replace(path)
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
    from safetensors.torch import save_file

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
    tmp = path.with_name(path.name + ".tmp")
    save_file({k: v.detach().clone().contiguous() for k, v in tensors.items()}, str(tmp),
              metadata={_CHECKPOINT_KEY: json.dumps(header)})
    tmp.replace(path)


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


def load_policy(path: Path) -> tuple[PolicyNet, dict[str, Any]]:
    """Load an exported policy. Its sidecar's ``sha256`` (written at export) is checked first: a
    corrupted byte inside a tensor would otherwise load silently as a different policy."""
    from safetensors import SafetensorError
    from safetensors.torch import load

    meta = read_json(path.with_suffix(".json"))
    if meta.get("features_version") != FEATURES_VERSION:
        raise ValueError(f"{path}: features version {meta.get('features_version')} != {FEATURES_VERSION}")
    payload = path.read_bytes()
    meta.setdefault("sha256", hashlib.sha256(payload).hexdigest())  # candidates exported before sidecars recorded it
    if hashlib.sha256(payload).hexdigest() != meta["sha256"]:
        raise ValueError(f"{path}: sha256 does not match its sidecar {path.with_suffix('.json').name} "
                         "(corrupted or replaced weights)")
    net = PolicyNet(meta["in_dim"], meta["out_dim"], meta["hidden"])
    try:
        net.load_state_dict(load(payload))
    except (SafetensorError, RuntimeError) as err:
        raise ValueError(f"{path}: not the weights its sidecar describes ({err})") from None
    net.eval()
    net.cache_numpy()
    return net, meta


def weights_path(domain: str) -> Path:
    return WEIGHTS_DIR / f"{domain}.safetensors"


# -- the safety filter -----------------------------------------------------------------------
@dataclass(frozen=True)
class SafetyFilter:
    """A look-ahead on the physics that damps the policy's action before a predicted fall.

    Each step it copies the env's ``MjData`` into a scratch one and simulates ``horizon`` steps:
    the policy's action scaled by ``scales[0]`` now, then the policy's own (noise-free) actions.
    If the torso leaves ``[z_min, z_max]`` or its up-vector's z drops below ``up_min`` before the
    torso is within the success radius, it tries the next scale; it returns the first scaled
    action with no predicted fall, else the one whose fall comes latest. The band is inside the
    benchmark's ([0.2, 1.0], up-z 0), so the demonstrator's action noise, which the look-ahead
    does not know, rarely carries it over the real edge. Why it exists: Ant6's PPO policy alone
    falls in up to 6 % of a task's episodes, mostly bounces just over the band's top while galloping
    (docs/experts_locomotion.md); SPEC §4 lets an expert observe whatever helps, and the physics
    is what helps here. Deterministic: the same state gives the same action."""

    horizon: int = 12
    z_max: float = 0.95
    z_min: float = 0.25
    up_min: float = 0.2
    scales: tuple[float, ...] = (1.0, 0.75, 0.5, 0.25, 0.0)

    @property
    def filter_id(self) -> str:
        return (f"lookahead(h={self.horizon},z=[{self.z_min},{self.z_max}],up={self.up_min},"
                f"scales={','.join(str(c) for c in self.scales)})")

    def steps_to_fall(self, env: AntEnv, scratch: Any, first: np.ndarray, net: "PolicyNet") -> int:
        """Steps until the predicted fall when ``first`` is applied now (``horizon + 1``: none)."""
        import mujoco

        mujoco.mj_copyData(scratch, env.model, env.data)
        action = first
        for k in range(self.horizon):
            # what gymnasium's MujocoEnv.do_simulation does, so that the prediction is exact
            scratch.ctrl[:] = np.clip(action, -1.0, 1.0)
            mujoco.mj_step(env.model, scratch, nstep=env.frame_skip)
            mujoco.mj_rnePostConstraint(env.model, scratch)
            if float(np.hypot(*(scratch.qpos[:2] - env.goal))) < env.goal_radius:
                return self.horizon + 1
            z = float(scratch.qpos[2])
            if not (self.z_min <= z <= self.z_max) or torso_up_z(scratch.qpos) < self.up_min:
                return k
            action = net.act(ant_features(scratch, env.goal))
        return self.horizon + 1

    def __call__(self, env: AntEnv, action: np.ndarray, net: "PolicyNet", scratch: Any) -> np.ndarray:
        best, latest = action, -1
        for c in self.scales:
            t = self.steps_to_fall(env, scratch, c * action, net)
            if t > self.horizon:
                return c * action
            if t > latest:
                best, latest = c * action, t
        return best


# The domains whose expert is its PPO policy behind a :class:`SafetyFilter`. Ant4 and HalfCheetah
# meet SPEC §4's bar without one, and their datasets stay as they were built.
SAFETY_FILTERS: dict[str, SafetyFilter] = {"Ant6": SafetyFilter()}


@dataclass
class LocomotionExpert:
    """A trained PPO actor acting on the unwrapped env (its mean action, through the domain's
    safety filter if it has one, plus demo noise)."""

    domain: str
    net: PolicyNet
    digest: str
    noise_std: float = 0.0
    safety: SafetyFilter | None = None
    # the safety filter's scratch MjData, made for (and kept with) the model it was last used on
    _scratch: tuple[Any, Any] | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def expert_id(self) -> str:
        guard = f",filter={self.safety.filter_id}" if self.safety is not None else ""
        return f"ppo-{self.domain}-v0(weights={self.digest[:12]},noise_std={self.noise_std}{guard})"

    def act(self, env: Any, rng: np.random.Generator | None = None) -> np.ndarray:
        action = self.net.act(features(env))
        if self.safety is not None:
            import mujoco

            if self._scratch is None or self._scratch[0] is not env.model:
                self._scratch = (env.model, mujoco.MjData(env.model))
            action = self.safety(env, action, self.net, self._scratch[1])
        if self.noise_std > 0:
            if rng is None:
                raise ValueError("a noisy expert needs an rng")
            action = action + rng.normal(0.0, self.noise_std, action.shape)
        return np.clip(action, -1.0, 1.0).astype(np.float32)


def load_expert(path: Path, domain: str, noise_std: float = 0.0, safety: bool = True) -> LocomotionExpert:
    """The policy in ``path`` as ``domain``'s expert; ``safety=False`` leaves out the domain's
    safety filter (to measure the policy alone)."""
    net, meta = load_policy(path)
    return LocomotionExpert(domain, net, meta["sha256"], noise_std, SAFETY_FILTERS.get(domain) if safety else None)


def get_locomotion_expert(domain: str, noise_std: float = DEMO_NOISE_STD, safety: bool = True) -> LocomotionExpert:
    """The shipped expert of ``domain`` (``xdio_bench/experts/weights/<domain>.safetensors``)."""
    path = weights_path(domain)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no weights for {domain} (train them with "
                                f"`python -m xdio_bench.experts.locomotion train {domain}`)")
    if "sha256" not in read_json(path.with_suffix(".json")):
        raise ValueError(f"{path}: its sidecar {path.with_suffix('.json').name} records no sha256")
    return load_expert(path, domain, noise_std, safety)


# -- evaluation ------------------------------------------------------------------------------
def evaluate_policy(expert: LocomotionExpert, domain: str, n_episodes: int = 100,
                    tasks: tuple[str, ...] | None = None, seed_base: int = EVAL_SEED) -> dict[str, dict[str, float]]:
    """Per task: success rate, mean return and mean steps to goal (over successes) of
    ``n_episodes`` episodes reset with seeds ``seed_base + i`` (action noise from the same seed)."""
    from xdio_bench.rollout import run_episode
    from xdio_bench.tasks import get_domain

    spec = get_domain(domain)
    out = {}
    for task in tasks or tuple(spec.tasks):
        env = spec.make(task)
        returns, steps, successes = [], [], []
        for i in range(n_episodes):
            seed = seed_base + i
            noise = np.random.default_rng(seed)
            ep = run_episode(env, lambda obs, noise=noise: expert.act(env, noise), seed)
            returns.append(ep.episode_return)
            successes.append(ep.success)
            if ep.success:
                steps.append(ep.length)
        env.close()
        out[task] = {"success_rate": float(np.mean(successes)), "mean_return": float(np.mean(returns)),
                     "mean_steps_to_goal": float(np.mean(steps)) if steps else float("nan"),
                     "n_episodes": n_episodes}
    return out


def random_returns(domain: str, n_episodes: int = 100) -> dict[str, dict[str, float]]:
    """The uniform random policy's per-task mean return and success rate (seeds as above)."""
    from xdio_bench.rollout import random_policy, run_episode
    from xdio_bench.tasks import get_domain

    spec = get_domain(domain)
    out = {}
    for task in spec.tasks:
        env = spec.make(task)
        eps = [run_episode(env, random_policy(env, EVAL_SEED + i), EVAL_SEED + i) for i in range(n_episodes)]
        env.close()
        out[task] = {"mean_return": float(np.mean([e.episode_return for e in eps])),
                     "success_rate": float(np.mean([e.success for e in eps])),
                     "mean_length": float(np.mean([e.length for e in eps]))}
    return out


def evaluate(domain: str, n_episodes: int = 100, noise_std: float = DEMO_NOISE_STD,
             path: Path | None = None, seed_base: int = EVAL_SEED, safety: bool = True) -> dict[str, dict[str, float]]:
    """Evaluate the shipped (or given) weights of ``domain`` on its 8 tasks, with the
    demonstrators' action noise by default (what the datasets and references use) and the
    domain's safety filter (``safety=False``: the policy alone)."""
    expert = load_expert(path or weights_path(domain), domain, noise_std, safety)
    return evaluate_policy(expert, domain, n_episodes, seed_base=seed_base)


def evaluate_expert(domain: str, n_episodes: int = 100) -> dict:
    """CLI hook: the per-task table of the shipped expert of ``domain``."""
    return evaluate(domain, n_episodes)


# -- training --------------------------------------------------------------------------------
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
    spec = get_domain(domain)
    if shaping:
        unknown = set(shaping) - set(SHAPING)
        if unknown:
            raise ValueError(f"unknown shaping keys {sorted(unknown)}; valid: {', '.join(SHAPING)}")
        atomic_write_json(out / SHAPING_FILE, {**_stored_shaping(out), **shaping})
    shaping = run_shaping(out)
    log(f"[{domain}] shaping {shaping}")

    def make_env(rank: int):
        def thunk():
            env = TrainingEnv(spec.make(next(iter(spec.tasks))), cfg["radius"], cfg["wide_yaw_prob"], shaping)
            env.reset(seed=seed * 1000 + rank)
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
        table = evaluate_policy(load_expert(path, domain, DEMO_NOISE_STD), domain, quick_episodes,
                                seed_base=SELECT_SEED)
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
    table = evaluate_policy(load_expert(path, domain, DEMO_NOISE_STD), domain, quick_episodes,
                            seed_base=SELECT_SEED)
    score = _score(table)
    with open(out / "evals.jsonl", "a") as f:
        f.write(json.dumps({"steps": steps, "path": path.name, "min_success": score[0], "mean_success": score[1],
                            "per_task": {k: v["success_rate"] for k, v in table.items()}}) + "\n")
    log(f"[{domain}] snapshot {path.name}: quick eval min {score[0]:.2f} mean {score[1]:.3f}")
    return path


def select(domain: str, out_dir: str | Path | None = None, n_candidates: int = 2, n_episodes: int = 100,
           install: bool = True, log=print) -> dict[str, Any]:
    """Evaluate the best ``n_candidates`` by quick score in full (on the selection seeds,
    ``SELECT_SEED + i``); evaluate the winner on the bar's seeds and install it in weights/."""
    out = Path(out_dir or Path("runs") / domain)
    rows = [json.loads(line) for line in open(out / "evals.jsonl")]
    rows.sort(key=lambda r: (r["min_success"], r["mean_success"], r["steps"]), reverse=True)
    seen, best = set(), None
    for row in rows:
        if row["path"] in seen or len(seen) >= n_candidates:
            continue
        seen.add(row["path"])
        path = out / "candidates" / row["path"]
        table = evaluate(domain, n_episodes, path=path, seed_base=SELECT_SEED)
        score = _score(table)
        log(f"[{domain}] full eval {row['path']}: min {score[0]:.2f} mean {score[1]:.3f}")
        if best is None or score > best[0]:
            best = (score, path, table)
    assert best is not None
    score, path, selection_table = best
    table = evaluate(domain, n_episodes, path=path)  # the bar's seeds, untouched by the selection
    bar = _score(table)
    log(f"[{domain}] {path.name} on the bar's seeds: min {bar[0]:.2f} mean {bar[1]:.3f}")
    summary = {"candidate": path.name, "min_success": bar[0], "mean_success": bar[1], "per_task": table,
               "selection": {"seed": SELECT_SEED, "min_success": score[0], "mean_success": score[1],
                             "per_task": selection_table}}
    atomic_write_json(out / "selected.json", summary)
    if install:
        WEIGHTS_DIR.mkdir(parents=True, exist_ok=True)
        meta = read_json(path.with_suffix(".json"))
        meta["sha256"] = hashlib.sha256(path.read_bytes()).hexdigest()
        meta["evaluation"] = {"n_episodes": n_episodes, "noise_std": DEMO_NOISE_STD, "seed": EVAL_SEED,
                              "per_task": table}
        shutil.copyfile(path, weights_path(domain))
        atomic_write_json(weights_path(domain).with_suffix(".json"), meta)
        log(f"[{domain}] installed {path.name} -> {weights_path(domain)}")
    return summary


def train_expert(domain: str, **kw: Any) -> dict[str, Any]:
    """CLI hook: train (resuming by default) the PPO expert of ``domain``; see :func:`train`."""
    if domain not in TRAIN_CONFIG:
        raise ValueError(f"no PPO expert for domain {domain!r}; valid: {', '.join(TRAIN_CONFIG)}")
    return train(domain, **kw)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m xdio_bench.experts.locomotion")
    sub = parser.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("train")
    t.add_argument("domain")
    t.add_argument("--steps", type=int, default=None)
    t.add_argument("--seed", type=int, default=0)
    t.add_argument("--out", default=None)
    t.add_argument("--no-resume", action="store_true")
    t.add_argument("--shaping", action="append", default=[], metavar="KEY=VALUE",
                   help=f"override a training-reward shaping weight from now on ({', '.join(SHAPING)})")
    t.add_argument("--quick-episodes", type=int, default=5, help="episodes per task of each candidate's quick eval")
    t.add_argument("--candidates", type=int, default=2, help="candidates evaluated in full at the end")
    s = sub.add_parser("select")
    s.add_argument("domain")
    s.add_argument("--out", default=None)
    s.add_argument("--candidates", type=int, default=2)
    n = sub.add_parser("snapshot")
    n.add_argument("domain")
    n.add_argument("--out", default=None)
    e = sub.add_parser("evaluate")
    e.add_argument("domain")
    e.add_argument("--episodes", type=int, default=100)
    e.add_argument("--random", action="store_true", help="the random policy instead")
    args = parser.parse_args(argv)

    def log(msg: str) -> None:
        print(time.strftime("%H:%M:%S"), msg, flush=True)

    if args.cmd == "train":
        shaping = {}
        for item in args.shaping:
            key, sep, value = item.partition("=")
            if not sep:
                parser.error(f"--shaping {item!r}: expected KEY=VALUE")
            shaping[key] = float(value)
        train_expert(args.domain, out_dir=args.out, total_steps=args.steps, seed=args.seed,
                     resume=not args.no_resume, shaping=shaping or None, quick_episodes=args.quick_episodes,
                     final_candidates=args.candidates, log=log)
    elif args.cmd == "snapshot":
        snapshot(args.domain, args.out, log=log)
    elif args.cmd == "select":
        select(args.domain, args.out, args.candidates, log=log)
    else:
        table = random_returns(args.domain, args.episodes) if args.random else evaluate_expert(args.domain, args.episodes)
        print(json.dumps(table, indent=2))


if __name__ == "__main__":
    main(sys.argv[1:])
