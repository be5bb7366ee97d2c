"""TCC baseline: correspondence through a temporally cycle-consistent embedding (TCC: Dwibedi,
Aytar, Tompson, Sermanet, Zisserman, "Temporal Cycle-Consistency Learning", CVPR 2019; across
embodiments as in XIRL: Zakka, Zeng, Florence, Tompson, Bohg, Dwibedi, CoRL 2021).

An encoder per domain embeds body states so that every state of one trajectory finds its
temporal counterpart in another trajectory of the same task. Trained on pairs of proxy
trajectories of one task, within each domain and across the two, with TCC's cycle-back
regression loss: for frames u_1..u_n of one trajectory and v_1..v_m of the other (embeddings),

    α_ij = softmax_j(−‖u_i − v_j‖² / (d τ)),    ṽ_i = Σ_j α_ij v_j          (soft nearest neighbour)
    β_ik = softmax_k(−‖ṽ_i − u_k‖² / (d τ)),    μ_i = Σ_k β_ik t_k,  σ_i² = Σ_k β_ik (t_k − μ_i)²
    loss = mean_i (t_i − μ_i)² / σ_i² + λ log σ_i                             (cycling back to i)

with TCC's defaults τ = 0.1, λ = 0.001, squared-L2 similarity scaled by the embedding size d.
Then, within each proxy task, each expert state is paired with its soft nearest neighbour among
the task's agent states (the α above, over all of them), and ψ is fitted on the pairs with the benchmark's regression
(baselines/common.py ``fit_pair_map``). Zero-shot: proxy tasks only (XIRL likewise learns from
the other embodiments' demos alone).

Departures, forced by this protocol:
* one encoder per domain (an MLP on standardised body states) where TCC and XIRL share one image
  encoder: the two domains' state vectors have different sizes and meanings;
* frame times t_k are normalised to [0, 1] (TCC regresses frame indices): trajectories of one
  task differ in length, across domains by up to a factor of 3;
* an order term across domains, λ_o mean_i (Σ_j α_ij t_j − t_i)² with λ_o = 1: with one encoder
  per domain, the alignment that runs one trajectory backwards against the other is as
  cycle-consistent as the right one (a bijection either way), and training finds it: without
  the term, the phases of the nearest-neighbour pairs on M-R2R (seed 0, 600 steps) correlate at
  −0.47. The term asks the soft nearest neighbour to sit at the same normalised time (what CCA
  pairs by);
* learning rate 1e-3 (TCC's 1e-4 is for a ResNet), 32 frames per trajectory and step (TCC
  samples 20–32).

Measured on M-R2R (seed 0, the ground-truth fingertip error of ψ on the inference demos):
7.1 cm. Variants tried: each domain's embeddings centred on their mean before pairing, 8.3 cm;
centred and paired with the hard nearest neighbour, 10.4 cm. A random linear map: 27.4 cm; gw:
2.6 cm (`xdio-bench eval METHOD --task xDIO/M-R2R-v0 --seeds 1` records it as `map_error`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from scipy.spatial.distance import cdist

from xdio_baselines.common import fit_pair_map, mlp
from xdio_bench.methods import AlignmentProblem, StateMap
from xdio_bench.references import proxy_moments
from xdio_bench.seeding import SALT_TCC, stream


@dataclass
class TCCConfig:
    embedding_dim: int = 32
    hidden: tuple[int, ...] = (128, 128)  # each encoder (leaky ReLU)
    temperature: float = 0.1  # τ (TCC)
    variance_lambda: float = 0.001  # λ (TCC)
    lambda_order: float = 1.0  # the order term, across domains (a departure: module doc)
    frames: int = 32  # frames sampled per trajectory and step
    steps: int = 2000
    learning_rate: float = 1e-3
    map_hidden: tuple[int, ...] = (256, 256)  # ψ's regression (the benchmark's MLP)
    map_steps: int = 3000
    map_learning_rate: float = 1e-3
    map_batch_size: int = 256


def cycle_back_regression(
    u: torch.Tensor, t_u: torch.Tensor, v: torch.Tensor, t_v: torch.Tensor, temperature: float, variance_lambda: float
) -> tuple[torch.Tensor, torch.Tensor]:
    """TCC's cycle-back regression loss from trajectory u (n, d) at times t_u (n,) through v (m, d)
    at times t_v (m,), and the order term: how far the soft nearest neighbour's time in v is from
    t_u (see the module doc)."""
    d = u.shape[1]
    alpha = torch.softmax(-(torch.cdist(u, v) ** 2) / (d * temperature), dim=1)
    soft_neighbours = alpha @ v
    beta = torch.softmax(-(torch.cdist(soft_neighbours, u) ** 2) / (d * temperature), dim=1)
    mu = beta @ t_u
    variance = (beta * (t_u[None, :] - mu[:, None]) ** 2).sum(1).clamp_min(1e-8)
    cycle = ((t_u - mu) ** 2 / variance + variance_lambda * 0.5 * torch.log(variance)).mean()
    order = ((alpha @ t_v - t_u) ** 2).mean()
    return cycle, order


def sample_frames(trajectory: np.ndarray, frames: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """``frames`` states of ``trajectory`` in time order (without replacement where it is long
    enough) and their normalised times."""
    n = len(trajectory)
    index = np.sort(rng.choice(n, frames, replace=n < frames))
    return trajectory[index], index / max(n - 1, 1)


def soft_nearest_neighbours(z_e: np.ndarray, z_a: np.ndarray, agent: np.ndarray, temperature: float) -> np.ndarray:
    """For each expert embedding, the agent states weighted by TCC's soft nearest neighbour
    α = softmax(−‖z_e − z_a‖² / (d τ)) (τ = 0: the nearest one)."""
    out = []
    for i in range(0, len(z_e), 512):  # in row blocks: a legged task holds tens of thousands of states
        d2 = cdist(z_e[i : i + 512], z_a, "sqeuclidean")
        if temperature == 0.0:
            out.append(agent[d2.argmin(1)])
            continue
        logits = -d2 / (z_e.shape[1] * temperature)
        w = np.exp(logits - logits.max(1, keepdims=True))
        out.append((w @ agent) / w.sum(1, keepdims=True))
    return np.concatenate(out)


class TCC:
    name = "tcc"
    config_class = TCCConfig

    def __init__(self, config: TCCConfig | None = None):
        self.config = config or TCCConfig()

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        cfg = self.config
        torch.set_num_threads(1)
        rng = stream(seed, SALT_TCC)
        torch.manual_seed(int(rng.integers(2**62)))
        mean_e, std_e = proxy_moments(problem.expert_proxy, problem.expert_structure.body)
        mean_a, std_a = proxy_moments(problem.agent_proxy, problem.agent_structure.body)
        data = {
            split: (
                [((t - mean_e) / std_e).astype(np.float32) for t in problem.expert_body(problem.expert_proxy[split])],
                [((t - mean_a) / std_a).astype(np.float32) for t in problem.agent_body(problem.agent_proxy[split])],
            )
            for split in problem.proxy_splits
        }
        encoders = (
            mlp(problem.expert_structure.body_dim, cfg.embedding_dim, cfg.hidden),
            mlp(problem.agent_structure.body_dim, cfg.embedding_dim, cfg.hidden),
        )
        params = [p for encoder in encoders for p in encoder.parameters()]
        opt = torch.optim.Adam(params, lr=cfg.learning_rate, foreach=True)
        # Within the expert domain, within the agent's, and across (both directions).
        kinds = ((0, 0), (1, 1), (0, 1), (1, 0))

        for _ in range(cfg.steps):
            split = problem.proxy_splits[rng.integers(len(problem.proxy_splits))]
            loss = torch.zeros(())
            for first, second in kinds:
                a = data[split][first][rng.integers(len(data[split][first]))]
                b = data[split][second][rng.integers(len(data[split][second]))]
                (x_u, t_u), (x_v, t_v) = sample_frames(a, cfg.frames, rng), sample_frames(b, cfg.frames, rng)
                u, v = encoders[first](torch.from_numpy(x_u)), encoders[second](torch.from_numpy(x_v))
                cycle, order = cycle_back_regression(
                    u,
                    torch.as_tensor(t_u, dtype=torch.float32),
                    v,
                    torch.as_tensor(t_v, dtype=torch.float32),
                    cfg.temperature,
                    cfg.variance_lambda,
                )
                loss = loss + cycle + (cfg.lambda_order * order if first != second else 0.0)
            opt.zero_grad(set_to_none=True)
            (loss / len(kinds)).backward()
            opt.step()

        xs, ys = [], []
        with torch.no_grad():
            for experts, agents in data.values():
                x, y = np.concatenate(experts), np.concatenate(agents)
                z_e = encoders[0](torch.from_numpy(x)).double().numpy()
                z_a = encoders[1](torch.from_numpy(y)).double().numpy()
                xs.append(x * std_e + mean_e)
                ys.append(soft_nearest_neighbours(z_e, z_a, y, cfg.temperature) * std_a + mean_a)
        return fit_pair_map(
            np.concatenate(xs),
            np.concatenate(ys),
            mean_a,
            std_a,
            cfg.map_hidden,
            cfg.map_steps,
            cfg.map_learning_rate,
            cfg.map_batch_size,
            rng,
        )
