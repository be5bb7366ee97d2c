"""What the baselines share: an MLP, grouped MLPs (one network a task, in one batched call), the
learned map ψ in the benchmark's units, and a map fitted on inferred pairs."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from xdio_bench.methods import StateMap
from xdio_bench.regression import fit_regression


def mlp(n_in: int, n_out: int, hidden: Sequence[int]) -> nn.Sequential:
    """Leaky-ReLU MLP with a linear output (encoders and decoders)."""
    layers: list[nn.Module] = []
    for width in hidden:
        layers += [nn.Linear(n_in, width), nn.LeakyReLU(0.2)]
        n_in = width
    layers.append(nn.Linear(n_in, n_out))
    return nn.Sequential(*layers)


class GroupedLinear(nn.Module):
    """``groups`` independent linear layers applied at once: input (G, B, n_in) -> (G, B, n_out).

    Every per-task network of the paper (D_A^j, D_E^j, q^j, P^j, P_z^T) is one group of a grouped
    MLP, so one batched matmul serves all tasks: on a CPU the cost of a small network is Python
    and dispatch overhead, and J separate networks cost J times as much.
    With ``spectral``, each group's weight is divided by its largest singular value, estimated
    by one power iteration per training forward (as torch.nn.utils.spectral_norm does).
    """

    def __init__(self, groups: int, n_in: int, n_out: int, *, spectral: bool = False):
        super().__init__()
        bound = 1.0 / np.sqrt(n_in)  # nn.Linear's default initialisation
        self.weight = nn.Parameter(torch.empty(groups, n_in, n_out).uniform_(-bound, bound))
        self.bias = nn.Parameter(torch.empty(groups, 1, n_out).uniform_(-bound, bound))
        self.spectral = spectral
        if spectral:
            self.register_buffer("u", F.normalize(torch.randn(groups, n_out), dim=1))

    def effective_weight(self) -> torch.Tensor:
        if not self.spectral:
            return self.weight
        w = self.weight
        with torch.no_grad():
            v = F.normalize(torch.bmm(w, self.u.unsqueeze(2)).squeeze(2), dim=1)
            if self.training:
                self.u.copy_(F.normalize(torch.bmm(v.unsqueeze(1), w).squeeze(1), dim=1))
        # σ = vᵀ W u with u, v constants (clone: a later forward updates u in place).
        sigma = torch.bmm(torch.bmm(v.unsqueeze(1), w), self.u.clone().unsqueeze(2))  # (G, 1, 1)
        return w / sigma

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.baddbmm(self.bias, x, self.effective_weight())


def grouped_mlp(groups: int, n_in: int, n_out: int, hidden: Sequence[int], *, spectral: bool = False) -> nn.Sequential:
    """``groups`` independent MLPs (one per task); ``spectral`` for the discriminators, where a
    Lipschitz critic keeps the adversarial game from exploding (the paper's spectral norm)."""
    layers: list[nn.Module] = []
    for width in hidden:
        layers += [GroupedLinear(groups, n_in, width, spectral=spectral), nn.LeakyReLU(0.2)]
        n_in = width
    layers.append(GroupedLinear(groups, n_in, n_out, spectral=spectral))
    return nn.Sequential(*layers)


class PerPair(nn.Module):
    """Apply a grouped per-state network to (G, B, 2, d) transitions -> (G, B, 2, out)."""

    def __init__(self, net: nn.Module):
        super().__init__()
        self.net = net

    def forward(self, pairs: torch.Tensor) -> torch.Tensor:
        g, b = pairs.shape[:2]
        return self.net(pairs.flatten(1, 2)).unflatten(1, (b, 2))


class LearnedMap:
    """ψ(s) = de-standardise_A(decoder(encoder(standardise_E(s)))), on (n, body_E) numpy arrays."""

    def __init__(
        self,
        encoder: nn.Module,
        decoder: nn.Module,
        mean_in: np.ndarray,
        std_in: np.ndarray,
        mean_out: np.ndarray,
        std_out: np.ndarray,
    ):
        self.encoder, self.decoder = encoder.eval(), decoder.eval()
        self.mean_in, self.std_in, self.mean_out, self.std_out = mean_in, std_in, mean_out, std_out

    def __call__(self, body_states: np.ndarray) -> np.ndarray:
        x = (np.asarray(body_states, dtype=np.float64) - self.mean_in) / self.std_in
        with torch.no_grad():
            y = self.decoder(self.encoder(torch.as_tensor(x, dtype=torch.float32))).double().numpy()
        return y * self.std_out + self.mean_out


def fit_pair_map(
    expert_states: np.ndarray,
    agent_states: np.ndarray,
    mean_a: np.ndarray,
    std_a: np.ndarray,
    hidden: Sequence[int],
    steps: int,
    learning_rate: float,
    batch_size: int,
    rng: np.random.Generator,
) -> StateMap:
    """ψ fitted on inferred pairs (expert body state -> agent body state) with the benchmark's
    own regression (the one BCO and the ceilings use), its targets standardised by the agent's
    proxy moments: how the methods that infer pairs (gw, tcc) turn them into a map."""
    target = (np.asarray(agent_states, np.float64) - mean_a) / std_a
    model = fit_regression(np.asarray(expert_states, np.float64), target, hidden, steps, learning_rate, batch_size, rng)
    return lambda body_states: model.numpy_forward(body_states) * std_a + mean_a
