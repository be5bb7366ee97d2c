"""What the baselines share: an MLP, the learned map ψ in the benchmark's units, and a map fitted
on inferred pairs."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch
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
