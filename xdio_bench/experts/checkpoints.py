"""The files a PPO training run writes, none of them a pickle: the exported policy (the actor and
the observation statistics as safetensors, a JSON sidecar beside it) and the resumable checkpoint
(networks, Adam's moments, the normaliser's statistics as tensors; counters as JSON in the file's
header). :mod:`xdio_bench.experts.training` writes and reads them."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from xdio_bench._io import atomic_write_bytes, atomic_write_json, sha256_bytes
from xdio_bench.experts.locomotion import FEATURES_VERSION, OBS_CLIP, OBS_EPS, PolicyNet


# -- export ---------------------------------------------------------------------------------
def export_policy(
    policy_state: dict[str, torch.Tensor], obs_mean: np.ndarray, obs_var: np.ndarray, path: Path, meta: dict[str, Any]
) -> None:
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
    atomic_write_json(
        path.with_suffix(".json"),
        {
            **meta,
            "sha256": digest,
            "in_dim": in_dim,
            "out_dim": out_dim,
            "hidden": hidden,
            "activation": "tanh",
            "obs_clip": OBS_CLIP,
            "obs_eps": OBS_EPS,
            "features_version": FEATURES_VERSION,
        },
    )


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
    header = {
        "format": CHECKPOINT_FORMAT,
        "num_timesteps": int(model.num_timesteps),
        "seed": model.seed,
        "param_groups": optim["param_groups"],
        "obs_count": float(venv.obs_rms.count),
        "ret_count": float(venv.ret_rms.count),
    }
    atomic_write_bytes(
        path,
        save(
            {k: v.detach().clone().contiguous() for k, v in tensors.items()},
            metadata={_CHECKPOINT_KEY: json.dumps(header)},
        ),
    )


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
    return {k[len("policy/") :]: v for k, v in tensors.items() if k.startswith("policy/")}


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
