"""CCA baseline (the paper's Table 1): a linear correspondence from canonical correlation analysis.

CCA needs paired samples, and the benchmark's proxy data are unpaired and unaligned. The pairing
used here is the fairest one that uses only what every method sees:

* within each proxy task, expert and agent trajectories are matched at random (a seeded
  permutation; the same task means the same goal, so any two trajectories are a plausible pair);
* each matched pair is aligned by *normalised time*: both trajectories are sampled at
  ``t / (L - 1)`` for ``L = max(len_E, len_A)`` points, taking the nearest stored step.

No temporal warping beyond that is learned (the IF baseline does that with DTW). The map then
projects an expert state with the expert's canonical weights and reconstructs an agent state
with the pseudo-inverse of the agent's weights: ψ(s) = ((s − μ_E)/σ_E) W_E W_A⁺ σ_A + μ_A.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from sklearn.cross_decomposition import CCA as SklearnCCA

from xdio_bench.methods import AlignmentProblem, StateMap
from xdio_bench.references import AffineMap, proxy_moments
from xdio_bench.seeding import SALT_CCA, stream


@dataclass
class CCAConfig:
    """``n_components=None`` means the smaller of the two body dimensions (the paper's choice:
    the largest embedding both domains can span)."""

    n_components: int | None = None
    max_iter: int = 2000  # sklearn's NIPALS iterations per component (its default, 500, can stop short)
    tol: float = 1e-6


def pair_by_normalised_time(
    expert: list[np.ndarray], agent: list[np.ndarray], rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Randomly match trajectories of one proxy task and pair their states at equal normalised
    time. Returns (n, body_E) and (n, body_A) arrays of paired states."""
    n = min(len(expert), len(agent))
    e_idx = rng.permutation(len(expert))[:n]
    a_idx = rng.permutation(len(agent))[:n]
    xs, ys = [], []
    for i, j in zip(e_idx, a_idx):
        e, a = expert[i], agent[j]
        t = np.linspace(0.0, 1.0, max(len(e), len(a)))
        xs.append(e[np.rint(t * (len(e) - 1)).astype(int)])
        ys.append(a[np.rint(t * (len(a) - 1)).astype(int)])
    return np.concatenate(xs), np.concatenate(ys)


class CCA:
    name = "cca"
    config_class = CCAConfig

    def __init__(self, config: CCAConfig | None = None):
        self.config = config or CCAConfig()

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        cfg = self.config
        rng = stream(seed, SALT_CCA)
        expert_body = {s: problem.expert_body(ts) for s, ts in problem.expert_proxy.items()}
        agent_body = {s: problem.agent_body(ts) for s, ts in problem.agent_proxy.items()}
        pairs = [pair_by_normalised_time(expert_body[s], agent_body[s], rng) for s in problem.proxy_splits]
        x = np.concatenate([p[0] for p in pairs]).astype(np.float64)
        y = np.concatenate([p[1] for p in pairs]).astype(np.float64)

        # Standardise with the proxy moments (the same statistics every method may use), so the
        # map is one affine map and sklearn's own scaling is not needed.
        mean_e, std_e = proxy_moments(problem.expert_proxy, problem.expert_structure.body)
        mean_a, std_a = proxy_moments(problem.agent_proxy, problem.agent_structure.body)
        k = cfg.n_components or min(problem.expert_structure.body_dim, problem.agent_structure.body_dim)
        xs, ys = (x - mean_e) / std_e, (y - mean_a) / std_a
        cca = SklearnCCA(n_components=k, scale=False, max_iter=cfg.max_iter, tol=cfg.tol)
        cca.fit(xs, ys)

        # sklearn centres on the paired samples' means (which differ slightly from the proxy
        # moments: the pairing reweights states). Fold both centrings into one affine map:
        # project with the expert's rotations (body_E, k), reconstruct with the pseudo-inverse
        # of the agent's (body_A, k) -> (k, body_A).
        mixing = cca.x_rotations_ @ np.linalg.pinv(cca.y_rotations_)
        offset = ys.mean(0) - xs.mean(0) @ mixing  # in the agent's standardised units
        return AffineMap(mean_e, std_e, mean_a + offset * std_a, std_a, mixing)
