"""The legged bodies' experts at run time: what they observe, their policy, their safety filter.

One goal-conditioned PPO policy per domain (Ant4, Ant6, HalfCheetah) solves all 8 arcs. It does
not observe the state the datasets record but egocentric features computed from the physics
(:func:`features`; an expert may observe whatever helps, docs/specification.md §4), the same on
every arc, which is what lets one policy serve them all. The policy ships as safetensors weights
with a JSON sidecar (``weights/<name>.safetensors``), checked against its sha256 on load and
run through numpy. Which weights, which features and which :class:`SafetyFilter` a domain's
expert uses is its ``ExpertSpec``, in its row of ``xdio_bench.tasks.DOMAINS``. Training them:
:mod:`xdio_bench.experts.training` (``xdio-bench experts train``); the model card:
docs/experts_locomotion.md.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from xdio_bench._io import read_json, sha256_bytes
from xdio_bench.envs.ant import AntEnv, torso_up_z
from xdio_bench.experts.base import DEMO_NOISE_STD
from xdio_bench.tasks import DOMAINS, expert_policies, get_domain

WEIGHTS_DIR = Path(__file__).parent / "weights"
FEATURES_VERSION = 1
OBS_CLIP = 10.0
OBS_EPS = 1e-8


# -- what the expert observes ----------------------------------------------------------------
def features(env: Any, kind: str) -> np.ndarray:
    """The expert's egocentric observation of the unwrapped locomotion ``env``, of the ``kind``
    its domain's ``ExpertSpec.features`` names (a key of :data:`FEATURES`)."""
    return FEATURES[kind](env)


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
    return np.concatenate(
        [
            [data.qpos[2]],
            -rot[2],
            rot.T @ data.qvel[:3],
            data.qvel[3:6],
            data.qpos[7:],
            data.qvel[6:],
            [gx / max(d, 1e-6), gy / max(d, 1e-6), min(d, 6.0)],
        ]
    )


def _cheetah_features(env: Any) -> np.ndarray:
    data = env.data
    ahead = float(np.clip(env.target[0] - data.qpos[0], -2.0, 7.0))  # the goal is rootx = 0
    return np.concatenate([data.qpos[1:], data.qvel, [ahead]])


# the goal, or the waypoint until it is passed, is ``env.target``
FEATURES: dict[str, Callable[[Any], np.ndarray]] = {
    "ant": lambda env: ant_features(env.data, env.target),
    "cheetah": _cheetah_features,
}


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


def load_policy(path: Path) -> tuple[PolicyNet, dict[str, Any]]:
    """Load an exported policy. Its sidecar's ``sha256`` (written at export) is checked first: a
    corrupted byte inside a tensor would otherwise load silently as a different policy."""
    from safetensors import SafetensorError
    from safetensors.torch import load

    meta = read_json(path.with_suffix(".json"))
    if meta.get("features_version") != FEATURES_VERSION:
        raise ValueError(f"{path}: features version {meta.get('features_version')} != {FEATURES_VERSION}")
    payload = path.read_bytes()
    meta.setdefault("sha256", sha256_bytes(payload))  # candidates exported before sidecars recorded it
    if sha256_bytes(payload) != meta["sha256"]:
        raise ValueError(
            f"{path}: sha256 does not match its sidecar {path.with_suffix('.json').name} "
            "(corrupted or replaced weights)"
        )
    net = PolicyNet(meta["in_dim"], meta["out_dim"], meta["hidden"])
    try:
        net.load_state_dict(load(payload))
    except (SafetensorError, RuntimeError) as err:
        raise ValueError(f"{path}: not the weights its sidecar describes ({err})") from None
    net.eval()
    net.cache_numpy()
    return net, meta


def policy_body(name: str) -> tuple[str, bool]:
    """The domain whose expert policy ``name`` is, and whether it is its route policy."""
    for domain in DOMAINS.values():
        if name in (domain.expert.policy, domain.expert.route_policy):
            return domain.name, name == domain.expert.route_policy
    raise ValueError(f"no PPO policy {name!r}; valid: {', '.join(expert_policies())}")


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
    does not know, rarely carries it over the real edge. Why it exists: the ants' policies alone
    fall too often to meet the bar, mostly bouncing over the band's top while galloping
    (docs/experts_locomotion.md gives the rates); docs/specification.md §4 lets an expert observe
    whatever helps, and the physics is what helps here. Deterministic: the same state gives the
    same action."""

    horizon: int = 12
    z_max: float = 0.95
    z_min: float = 0.25
    up_min: float = 0.2
    scales: tuple[float, ...] = (1.0, 0.75, 0.5, 0.25, 0.0)

    @property
    def filter_id(self) -> str:
        return (
            f"lookahead(h={self.horizon},z=[{self.z_min},{self.z_max}],up={self.up_min},"
            f"scales={','.join(str(c) for c in self.scales)})"
        )

    def steps_to_fall(self, env: AntEnv, scratch: Any, first: np.ndarray, net: PolicyNet) -> int:
        """Steps until the predicted fall when ``first`` is applied now (``horizon + 1``: none)."""
        import mujoco

        mujoco.mj_copyData(scratch, env.model, env.data)
        action = first
        for k in range(self.horizon):
            # what gymnasium's MujocoEnv.do_simulation does, so that the prediction is exact
            scratch.ctrl[:] = np.clip(action, -1.0, 1.0)
            mujoco.mj_step(env.model, scratch, nstep=env.frame_skip)
            mujoco.mj_rnePostConstraint(env.model, scratch)
            if float(np.hypot(*(scratch.qpos[:2] - env.target))) < env.goal_radius:
                return self.horizon + 1
            z = float(scratch.qpos[2])
            if not (self.z_min <= z <= self.z_max) or torso_up_z(scratch.qpos) < self.up_min:
                return k
            action = net.act(ant_features(scratch, env.target))
        return self.horizon + 1

    def __call__(self, env: AntEnv, action: np.ndarray, net: PolicyNet, scratch: Any) -> np.ndarray:
        best, latest = action, -1
        for c in self.scales:
            t = self.steps_to_fall(env, scratch, c * action, net)
            if t > self.horizon:
                return c * action
            if t > latest:
                best, latest = c * action, t
        return best


@dataclass
class LocomotionExpert:
    """A trained PPO actor acting on the unwrapped env (its mean action, through the domain's
    safety filter if it has one, plus demo noise)."""

    domain: str
    net: PolicyNet
    digest: str
    observes: str  # the features it observes (a key of FEATURES)
    noise_std: float = 0.0
    safety: SafetyFilter | None = None
    route_safety: SafetyFilter | None = None  # the filter on routes with a waypoint, if ``safety`` is None
    route_net: PolicyNet | None = None  # the policy on routes with a waypoint, if not ``net``
    route_digest: str = ""
    # the safety filter's scratch MjData, made for (and kept with) the model it was last used on
    _scratch: tuple[Any, Any] | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def expert_id(self) -> str:
        guard = f",filter={self.safety.filter_id}" if self.safety is not None else ""
        if self.route_safety is not None:
            guard += f",route_filter={self.route_safety.filter_id}"
        if self.route_net is not None:
            guard += f",route_weights={self.route_digest[:12]}"
        return f"ppo-{self.domain}-v0(weights={self.digest[:12]},noise_std={self.noise_std}{guard})"

    def act(self, env: Any, rng: np.random.Generator | None = None) -> np.ndarray:
        net = self.net
        route_policy = get_domain(self.domain).expert.route_policy
        if env.via is not None and route_policy is not None:
            if self.route_net is None:
                raise FileNotFoundError(
                    f"{weights_path(route_policy)}: {self.domain} has no policy for routes "
                    f"(train it with `xdio-bench experts train {route_policy}`)"
                )
            net = self.route_net
        action = net.act(features(env, self.observes))
        safety = self.safety if self.safety is not None or env.via is None else self.route_safety
        if safety is not None:
            import mujoco

            if self._scratch is None or self._scratch[0] is not env.model:
                self._scratch = (env.model, mujoco.MjData(env.model))
            action = safety(env, action, net, self._scratch[1])  # it looks ahead with the acting policy
        if self.noise_std > 0:
            if rng is None:
                raise ValueError("a noisy expert needs an rng")
            action = action + rng.normal(0.0, self.noise_std, action.shape)
        return np.clip(action, -1.0, 1.0).astype(np.float32)


def load_expert(
    path: Path, domain: str, noise_std: float = 0.0, safety: bool = True, route_path: Path | None = None
) -> LocomotionExpert:
    """The policy in ``path`` as ``domain``'s expert (with the policy in ``route_path`` on routes,
    if given); ``safety=False`` leaves out the domain's safety filters (to measure the policy alone)."""
    spec = get_domain(domain).expert
    net, meta = load_policy(path)
    route_net, route_meta = load_policy(route_path) if route_path is not None else (None, {})
    return LocomotionExpert(
        domain,
        net,
        meta["sha256"],
        str(spec.features),
        noise_std,
        safety_filter(domain) if safety else None,
        safety_filter(domain, routes=True) if safety else None,
        route_net,
        route_meta.get("sha256", ""),
    )


def safety_filter(domain: str, routes: bool = False) -> SafetyFilter | None:
    """The filter ``domain``'s expert acts through on every task (``routes``: the one it acts
    through on tasks with a waypoint only), from its ``ExpertSpec``; None: the policy alone."""
    spec = get_domain(domain).expert
    fields = spec.route_safety_filter if routes else spec.safety_filter
    return None if fields is None else SafetyFilter(**fields)


def shipped_weights(name: str) -> Path:
    """``weights/<name>.safetensors``, present and with the sha256 its sidecar must record (which
    :func:`load_policy` then checks)."""
    path = weights_path(name)
    if not path.exists():
        raise FileNotFoundError(f"{path}: no weights for {name} (train them with `xdio-bench experts train {name}`)")
    if "sha256" not in read_json(path.with_suffix(".json")):
        raise ValueError(f"{path}: its sidecar {path.with_suffix('.json').name} records no sha256")
    return path


def get_locomotion_expert(domain: str, noise_std: float = DEMO_NOISE_STD, safety: bool = True) -> LocomotionExpert:
    """The shipped expert of ``domain`` (its ``ExpertSpec``'s weights in ``xdio_bench/experts/weights/``,
    and its route policy's where it has one)."""
    spec = get_domain(domain).expert
    if spec.kind != "ppo" or spec.policy is None:
        raise ValueError(f"{domain}'s expert is {spec.kind}, not a PPO policy")
    route = spec.route_policy
    route_path = shipped_weights(route) if route is not None and weights_path(route).exists() else None
    return load_expert(shipped_weights(spec.policy), domain, noise_std, safety, route_path)
