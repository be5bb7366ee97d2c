"""GW baseline: cross-domain correspondence by Gromov-Wasserstein optimal transport, after GWIL
(Fickinger, Cohen, Russell, Amos, "Cross-Domain Imitation Learning via Optimal Transport",
ICLR 2022).

Two domains share no coordinates, but each has its own geometry: GW couples the states of an
expert trajectory with those of an agent trajectory so that states close to each other in one
domain are coupled with states close to each other in the other, with no pairing and no shared
space. Here, for each proxy task (the same goal in both domains):

1. draw ``pairs_per_task`` (expert trajectory, agent trajectory) pairs at random (seeded);
2. thin each trajectory to at most ``max_states`` states evenly spaced in time (GWIL couples
   whole trajectories; a GW iteration costs O(n²m + nm²), so long trajectories are thinned);
3. couple their standardised body states with entropic GW (POT's
   ``ot.gromov.entropic_gromov_wasserstein``, square loss, uniform weights, each domain's
   Euclidean distance matrix scaled to a maximum of 1);
4. project each expert state onto the agent trajectory by the coupling's barycentre,
   ŷ_i = Σ_j T_ij y_j / Σ_j T_ij: one inferred pair per expert state.

The pairs of every task are pooled and ψ is fitted on them with the benchmark's regression
(baselines/common.py ``fit_pair_map``).

Departure from GWIL, forced by this protocol: GWIL turns the coupling into a reward for an RL
agent that interacts with its domain; a method here never touches an environment and must return
a state map, so the coupling gives pairs and the pairs a map (the barycentric projection is the
usual reading of a coupling as a map). Like GWIL, the solver starts from the product coupling.
A trajectory and its time reversal preserve the same distances, so a reversed coupling is an
optimum too; measured on V-R2R and M-R2R (seed 0, 5 pairs per task), no coupling came out
reversed (the barycentre's time index correlates with the expert's at a median 0.997).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import ot
from scipy.spatial.distance import cdist

from xdio_baselines.common import fit_pair_map
from xdio_bench.methods import AlignmentProblem, StateMap
from xdio_bench.references import proxy_moments
from xdio_bench.seeding import SALT_GW, stream


@dataclass
class GWConfig:
    epsilon: float = 5e-3  # entropic regularisation, on distance matrices scaled to max 1
    pairs_per_task: int = 10  # trajectory pairs coupled per proxy task
    max_states: int = 100  # states kept per trajectory (evenly spaced in time)
    max_iter: int = 200  # GW outer iterations (POT's PGD solver)
    tol: float = 1e-7
    sinkhorn_iterations: int = 5000  # per outer iteration (POT's default, 1000, can stop short at this epsilon)
    hidden: tuple[int, ...] = (256, 256)  # ψ's regression (the benchmark's MLP)
    steps: int = 3000
    learning_rate: float = 1e-3
    batch_size: int = 256


def thin(trajectory: np.ndarray, max_states: int) -> np.ndarray:
    """At most ``max_states`` states of ``trajectory``, evenly spaced in time, first and last kept."""
    if len(trajectory) <= max_states:
        return trajectory
    return trajectory[np.rint(np.linspace(0, len(trajectory) - 1, max_states)).astype(int)]


def gw_coupling(expert: np.ndarray, agent: np.ndarray, cfg: GWConfig) -> np.ndarray:
    """The entropic GW coupling (len(expert), len(agent)) of two standardised body-state
    trajectories, NaNs (where Sinkhorn underflowed) read as no mass."""
    c_e, c_a = cdist(expert, expert), cdist(agent, agent)
    c_e, c_a = c_e / max(c_e.max(), 1e-12), c_a / max(c_a.max(), 1e-12)
    p, q = ot.unif(len(expert)), ot.unif(len(agent))
    coupling = ot.gromov.entropic_gromov_wasserstein(
        c_e,
        c_a,
        p,
        q,
        loss_fun="square_loss",
        epsilon=cfg.epsilon,
        max_iter=cfg.max_iter,
        tol=cfg.tol,
        numItermax=cfg.sinkhorn_iterations,
    )
    return np.nan_to_num(np.asarray(coupling, np.float64))


def gw_pairs(expert: np.ndarray, agent: np.ndarray, cfg: GWConfig) -> np.ndarray:
    """The barycentric projection (len(expert), d_A) of ``expert`` onto ``agent`` under their
    entropic GW coupling (both standardised body-state trajectories)."""
    return barycentres(gw_coupling(expert, agent, cfg), agent)


def barycentres(coupling: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Each row's coupling-weighted mean of ``values`` (one row per coupled state)."""
    # A row with no mass (Sinkhorn underflowed there) keeps no pair: marked NaN, dropped by fit.
    mass = coupling.sum(1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(mass > 1e-300, coupling @ values / mass, np.nan)


class GW:
    name = "gw"
    config_class = GWConfig

    def __init__(self, config: GWConfig | None = None):
        self.config = config or GWConfig()

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        cfg = self.config
        rng = stream(seed, SALT_GW)
        mean_e, std_e = proxy_moments(problem.expert_proxy, problem.expert_structure.body)
        mean_a, std_a = proxy_moments(problem.agent_proxy, problem.agent_structure.body)
        xs, ys = [], []
        for split in problem.proxy_splits:
            experts = [(t - mean_e) / std_e for t in problem.expert_body(problem.expert_proxy[split])]
            agents = [(t - mean_a) / std_a for t in problem.agent_body(problem.agent_proxy[split])]
            for _ in range(cfg.pairs_per_task):
                e = thin(np.asarray(experts[rng.integers(len(experts))], np.float64), cfg.max_states)
                a = thin(np.asarray(agents[rng.integers(len(agents))], np.float64), cfg.max_states)
                xs.append(e * std_e + mean_e)
                ys.append(gw_pairs(e, a, cfg) * std_a + mean_a)
        x, y = np.concatenate(xs), np.concatenate(ys)
        kept = np.isfinite(y).all(1)
        return fit_pair_map(
            x[kept], y[kept], mean_a, std_a, cfg.hidden, cfg.steps, cfg.learning_rate, cfg.batch_size, rng
        )
