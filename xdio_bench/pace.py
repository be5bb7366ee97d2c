"""Time courses: resampling a demo in time, and the pace of an agent relative to an expert.

A per-state map keeps the expert's time course: mapped demos of an Ant6 expert walk at the
Ant6's pace, 1.3 times as many steps as the Ant4 agent needs. ``retime`` resamples a demo to
another length along the same path; ``pace_ratio`` is how much faster the agent is than the
expert, measured where a method may look: the two domains' proxy demos of the same proxy tasks.
With ``BCOConfig.match_pace`` set (a setting a run may choose; no shipped task or suite sets it,
docs/headroom.md) the imitation step retimes every mapped demo by it before BC (docs/protocol.md);
``xdio-bench diagnose``'s ``tempo-F`` rows retime the agent's own demos by F to show how much a
wrong pace costs.
"""

from __future__ import annotations

import numpy as np

from xdio_bench.envs.base import StateStructure


def rate_dims(structure: StateStructure) -> np.ndarray:
    """Indices of the body dims that are rates of change (named ``d…``, ``vel_…``, ``angvel_…``)."""
    names = structure.names[structure.body]
    return np.array([i for i, n in enumerate(names) if n.startswith(("d", "vel_", "angvel_"))], dtype=int)


def retime(demo: np.ndarray, factor: float, structure: StateStructure) -> np.ndarray:
    """``demo`` (T + 1, dim) resampled to round(factor T) + 1 states over the same path:
    positions interpolated, rates divided by ``factor`` (so the demo stays self-consistent), the
    goal dims held, not blended."""
    steps = len(demo) - 1
    n = max(int(round(factor * steps)), 1) + 1
    at = np.linspace(0.0, steps, n)
    body = structure.body
    out = np.empty((n, demo.shape[1]))
    for j in range(body.stop):
        out[:, j] = np.interp(at, np.arange(steps + 1), demo[:, j])
    out[:, rate_dims(structure)] /= factor
    out[:, structure.goal] = demo[np.floor(at).astype(int), structure.goal]
    return out


def pace_ratio(expert_proxy: dict[str, list[np.ndarray]], agent_proxy: dict[str, list[np.ndarray]]) -> float:
    """Mean length of the agent's proxy demos over the expert's, on the proxy tasks both hold:
    the factor that turns an expert-paced demo into an agent-paced one (Ant6 -> Ant4: 0.76)."""
    shared = [s for s in expert_proxy if s in agent_proxy]
    if not shared:
        raise ValueError("no proxy task with demos of both domains to measure the pace on")

    def mean_length(demos: dict[str, list[np.ndarray]]) -> float:
        return float(np.mean([len(d) - 1 for s in shared for d in demos[s]]))

    return mean_length(agent_proxy) / mean_length(expert_proxy)
