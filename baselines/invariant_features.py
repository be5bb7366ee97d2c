"""IF baseline (the paper's Table 1): invariant feature spaces, Gupta et al. (ICLR 2017), with
Dynamic Time Warping re-pairing.

Gupta et al. learn encoders f_E, f_A into a shared feature space from *paired* states of both
domains, with decoders that reconstruct each domain's state from its features (so the features
cannot collapse to a constant). The benchmark's data are unpaired, so pairs are bootstrapped as in
their unaligned setting:

1. round 0: within each proxy task, expert and agent trajectories are matched at random (seeded)
   and paired by time step (t with t, up to the shorter length);
2. train the encoders and decoders on the current pairs;
3. re-pair: for every matched trajectory pair, the DTW warping path between the two trajectories
   *in feature space* (``dtaidistance.dtw_ndim.warping_path``) gives the new state pairs; go to 2.

The map is the expert encoder followed by the agent decoder: ψ(s) = Dec_A(f_E(s)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F
from dtaidistance import dtw_ndim

from xdio_baselines.common import LearnedMap, mlp
from xdio_bench.methods import AlignmentProblem, StateMap
from xdio_bench.references import proxy_moments
from xdio_bench.seeding import SALT_INVARIANT_FEATURES, stream


@dataclass
class IFConfig:
    hidden: tuple[int, ...] = (128, 64)  # encoders; decoders mirror it; leaky ReLU (Gupta et al.)
    feature_dim: int | None = None  # None: the smaller body dimension
    rounds: int = 3  # round 0 pairs by time step, rounds 1.. by DTW in feature space
    steps_per_round: int = 1000
    batch_size: int = 256
    learning_rate: float = 1e-3
    lambda_reconstruction: float = 1.0


def time_step_pairs(e: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = min(len(e), len(a))
    return np.arange(n), np.arange(n)


def dtw_pairs(f_e: np.ndarray, f_a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    path = np.asarray(dtw_ndim.warping_path(f_e.astype(np.float64), f_a.astype(np.float64)))
    return path[:, 0], path[:, 1]


class InvariantFeatures:
    name = "if"
    config_class = IFConfig

    def __init__(self, config: IFConfig | None = None):
        self.config = config or IFConfig()

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        cfg = self.config
        torch.set_num_threads(1)
        torch.manual_seed(seed)
        rng = stream(seed, SALT_INVARIANT_FEATURES)
        dim_e, dim_a = problem.expert_structure.body_dim, problem.agent_structure.body_dim
        features = cfg.feature_dim or min(dim_e, dim_a)
        mean_e, std_e = proxy_moments(problem.expert_proxy, problem.expert_structure.body)
        mean_a, std_a = proxy_moments(problem.agent_proxy, problem.agent_structure.body)

        # Standardised trajectories, matched at random within each proxy task (fixed for all rounds).
        matched: list[tuple[np.ndarray, np.ndarray]] = []
        for split in problem.proxy_splits:
            experts = [(t - mean_e) / std_e for t in problem.expert_body(problem.expert_proxy[split])]
            agents = [(t - mean_a) / std_a for t in problem.agent_body(problem.agent_proxy[split])]
            n = min(len(experts), len(agents))
            for i, j in zip(rng.permutation(len(experts))[:n], rng.permutation(len(agents))[:n]):
                matched.append((experts[i].astype(np.float32), agents[j].astype(np.float32)))

        enc_e, enc_a = mlp(dim_e, features, cfg.hidden), mlp(dim_a, features, cfg.hidden)
        dec_e, dec_a = mlp(features, dim_e, cfg.hidden[::-1]), mlp(features, dim_a, cfg.hidden[::-1])
        params = [p for net in (enc_e, enc_a, dec_e, dec_a) for p in net.parameters()]
        # foreach: one call per Adam operation for all tensors; the same weights bit for bit as the
        # default loop on the CPU (see baselines/xdio.py's FOREACH), in less Python time.
        opt = torch.optim.Adam(params, lr=cfg.learning_rate, foreach=True)

        for round_ in range(cfg.rounds):
            # Pair the states of every matched trajectory pair: by time step, then by DTW.
            xs, ys = [], []
            with torch.no_grad():
                for e, a in matched:
                    if round_ == 0:
                        i, j = time_step_pairs(e, a)
                    else:
                        i, j = dtw_pairs(enc_e(torch.from_numpy(e)).numpy(), enc_a(torch.from_numpy(a)).numpy())
                    xs.append(e[i])
                    ys.append(a[j])
            x, y = torch.from_numpy(np.concatenate(xs)), torch.from_numpy(np.concatenate(ys))
            for _ in range(cfg.steps_per_round):
                idx = torch.as_tensor(rng.integers(0, len(x), cfg.batch_size))
                s_e, s_a = x[idx], y[idx]
                f_e, f_a = enc_e(s_e), enc_a(s_a)
                # Pairs must share features. Dividing by the features' variance stops the trivial
                # solution of shrinking every feature towards 0 (which the decoders could undo).
                scale = 0.5 * (f_e.var(0).mean() + f_a.var(0).mean()) + 1e-6
                align = F.mse_loss(f_e, f_a) / scale
                reconstruction = F.mse_loss(dec_e(f_e), s_e) + F.mse_loss(dec_a(f_a), s_a)
                loss = align + cfg.lambda_reconstruction * reconstruction
                opt.zero_grad(set_to_none=True)
                loss.backward()
                opt.step()
        return LearnedMap(enc_e, dec_a, mean_e, std_e, mean_a, std_a)
