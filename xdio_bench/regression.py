"""The benchmark's regression: an MLP fitted by mean squared error with Adam, seeded and exactly
reproducible. BCO's inverse model and policy (xdio_bench/evaluation/bco.py), the ceilings' fits
and the baselines that infer state pairs (baselines/common.py ``fit_pair_map``) all use it, so it
sits below all of them."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch
from torch import nn


class MLP(nn.Module):
    """An MLP with standardised inputs; ``numpy_forward`` serves rollouts without autograd."""

    def __init__(self, n_in: int, n_out: int, hidden: Sequence[int], mean: np.ndarray, std: np.ndarray):
        super().__init__()
        layers: list[nn.Module] = []
        for width in hidden:
            layers += [nn.Linear(n_in, width), nn.ReLU()]
            n_in = width
        layers.append(nn.Linear(n_in, n_out))
        self.net = nn.Sequential(*layers)
        self.register_buffer("mean", torch.as_tensor(mean, dtype=torch.float32))
        self.register_buffer("std", torch.as_tensor(np.maximum(std, 1e-6), dtype=torch.float32))
        self._numpy: list[tuple[np.ndarray, np.ndarray]] | None = None

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net((x - self.mean) / self.std)

    def numpy_forward(self, x: np.ndarray) -> np.ndarray:
        if self._numpy is None:
            self._numpy = [
                (m.weight.detach().numpy().T.astype(np.float64), m.bias.detach().numpy().astype(np.float64))
                for m in self.net
                if isinstance(m, nn.Linear)
            ]
        h = (np.asarray(x, dtype=np.float64) - self.mean.numpy()) / self.std.numpy()
        for i, (w, b) in enumerate(self._numpy):
            h = h @ w + b
            if i < len(self._numpy) - 1:
                h = np.maximum(h, 0.0)
        return h


def fit_regression(
    x: np.ndarray,
    y: np.ndarray,
    hidden: Sequence[int],
    steps: int,
    lr: float,
    batch_size: int,
    rng: np.random.Generator,
) -> MLP:
    """Mean-squared-error regression of ``y`` on ``x`` with Adam, minibatches drawn from ``rng``.

    The initial weights are seeded from ``rng`` too, so a fit does not depend on what else ran
    before it in the process (a cached inverse model, a method's own use of torch).
    """
    torch.manual_seed(int(rng.integers(2**62)))
    model = MLP(x.shape[1], y.shape[1], hidden, x.mean(0), x.std(0))
    # Standardised once for all steps rather than per minibatch inside MLP.forward: the same
    # elementwise float32 ops on the same values, so the same bits.
    xt = (torch.as_tensor(x, dtype=torch.float32) - model.mean) / model.std
    yt = torch.as_tensor(y, dtype=torch.float32)
    layers = [(m.weight, m.bias) for m in model.net if isinstance(m, nn.Linear)]
    adam = _Adam([p for layer in layers for p in layer], lr)
    # Decay to a tenth over the last third: the fit settles instead of jittering at the end
    # (torch's MultiStepLR(milestones=[2/3 of the steps], gamma=0.1), which every shipped result
    # used: from step ``milestone`` on, lr * 0.1; a milestone of 0 applies from the start).
    milestone = int(steps * 2 / 3)
    n, b = len(x), min(batch_size, len(x))
    step = 0
    for first in range(0, steps, _INDEX_CHUNK):
        # Minibatch indices drawn a chunk of steps at a time: Generator.integers fills an array
        # element by element from the same stream, so this is the same sequence (and leaves
        # ``rng`` in the same state) as one draw per step, with one call instead of hundreds.
        chunk = torch.as_tensor(rng.integers(0, n, (min(_INDEX_CHUNK, steps - first), b)))
        for idx in chunk:
            h = xt[idx]
            for i, (w, bias) in enumerate(layers):  # MLP.net without nn.Module's call overhead
                h = torch.nn.functional.linear(h, w, bias)
                if i < len(layers) - 1:
                    h = torch.relu(h)
            loss = ((h - yt[idx]) ** 2).mean()
            grads = torch.autograd.grad(loss, adam.params)
            adam.step(grads, lr * 0.1 if step >= milestone else lr)
            step += 1
    model.eval()
    return model


class _Adam:
    """torch.optim.Adam's update (defaults: betas (0.9, 0.999), eps 1e-8, no weight decay) in
    the order of operations of its foreach path, without the per-step bookkeeping of
    ``Optimizer.step`` (profiler hooks, state lookups, grouping), a third of a small fit's time.

    Bit for bit what ``torch.optim.Adam`` gives on the CPU (tests/test_inverse_store.py checks
    it against the loop every shipped result was computed with): each ``_foreach_*`` op applies
    the single-tensor kernel to each tensor in turn, and the scalars (bias corrections, step
    size) are computed with the same Python float arithmetic as torch's.
    """

    def __init__(
        self, params: list[torch.Tensor], lr: float, betas: tuple[float, float] = (0.9, 0.999), eps: float = 1e-8
    ) -> None:
        self.params = params
        self.beta1, self.beta2 = betas
        self.eps = eps
        self.exp_avgs = [torch.zeros_like(p, memory_format=torch.preserve_format) for p in params]
        self.exp_avg_sqs = [torch.zeros_like(p, memory_format=torch.preserve_format) for p in params]
        self.count = 0

    @torch.no_grad()
    def step(self, grads: tuple[torch.Tensor, ...], lr: float) -> None:
        beta1, beta2 = self.beta1, self.beta2
        self.count += 1
        step = float(self.count)  # torch keeps the count as a float32 tensor and reads it back
        torch._foreach_lerp_(self.exp_avgs, grads, 1 - beta1)
        torch._foreach_mul_(self.exp_avg_sqs, beta2)
        torch._foreach_addcmul_(self.exp_avg_sqs, grads, grads, 1 - beta2)
        bias_correction1 = 1 - beta1**step
        bias_correction2 = 1 - beta2**step
        step_size = (lr / bias_correction1) * -1
        denom = torch._foreach_sqrt(self.exp_avg_sqs)
        torch._foreach_div_(denom, bias_correction2**0.5)
        torch._foreach_add_(denom, self.eps)
        torch._foreach_addcdiv_(self.params, self.exp_avgs, denom, step_size)


# Steps whose minibatch indices are drawn at once (2 MB of int64 at batch 256).
_INDEX_CHUNK = 1_000
