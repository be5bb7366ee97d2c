"""The networks the baselines share: an MLP and the learned map ψ in the benchmark's units."""

from __future__ import annotations

from typing import Sequence

import numpy as np
import torch
from torch import nn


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

    def __init__(self, encoder: nn.Module, decoder: nn.Module, mean_in: np.ndarray, std_in: np.ndarray,
                 mean_out: np.ndarray, std_out: np.ndarray):
        self.encoder, self.decoder = encoder.eval(), decoder.eval()
        self.mean_in, self.std_in, self.mean_out, self.std_out = mean_in, std_in, mean_out, std_out

    def __call__(self, body_states: np.ndarray) -> np.ndarray:
        x = (np.asarray(body_states, dtype=np.float64) - self.mean_in) / self.std_in
        with torch.no_grad():
            y = self.decoder(self.encoder(torch.as_tensor(x, dtype=torch.float32))).double().numpy()
        return y * self.std_out + self.mean_out
