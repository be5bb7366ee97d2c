"""Per-step cost of the imitation step's regression fits: the old loop (every shipped result),
the shipped one, and two result-changing alternatives that were measured and not shipped.
Not part of the product (docs/sweeps.md, "A cheaper suite"):

    python scripts/fit_cost.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from test_inverse_store import reference_fit_regression  # noqa: E402  (the old loop)

from xdio_bench.regression import MLP, fit_regression  # noqa: E402


def fused_fit(x, y, hidden, steps, lr, b, rng):
    """The old loop with Adam(fused=True) (no lr drop: timing only)."""
    torch.manual_seed(int(rng.integers(2**62)))
    model = MLP(x.shape[1], y.shape[1], hidden, x.mean(0), x.std(0))
    opt = torch.optim.Adam(model.parameters(), lr=lr, fused=True)
    xt, yt = torch.as_tensor(x, dtype=torch.float32), torch.as_tensor(y, dtype=torch.float32)
    for _ in range(steps):
        idx = torch.as_tensor(rng.integers(0, len(x), b))
        loss = ((model(xt[idx]) - yt[idx]) ** 2).mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
    return model


def batched_fit(xs, ys, hidden, steps, lr, b, rng):
    """G regressions as one model: weights (G, in, out), one baddbmm per layer per step."""
    g = len(xs)
    dims = [xs[0].shape[1], *hidden, ys[0].shape[1]]
    ws = [torch.nn.Parameter(torch.randn(g, i, o) / i**0.5) for i, o in zip(dims[:-1], dims[1:])]
    bs = [torch.nn.Parameter(torch.zeros(g, 1, o)) for o in dims[1:]]
    opt = torch.optim.Adam(ws + bs, lr=lr, foreach=True)
    xt = torch.stack([torch.as_tensor(x, dtype=torch.float32) for x in xs])
    yt = torch.stack([torch.as_tensor(y, dtype=torch.float32) for y in ys])
    for _ in range(steps):
        idx = torch.as_tensor(rng.integers(0, xt.shape[1], (g, b)))
        h = torch.gather(xt, 1, idx[..., None].expand(-1, -1, xt.shape[2]))
        t = torch.gather(yt, 1, idx[..., None].expand(-1, -1, yt.shape[2]))
        for j, (w, bias) in enumerate(zip(ws, bs)):
            h = torch.baddbmm(bias, h, w)
            if j < len(ws) - 1:
                h = torch.relu(h)
        loss = ((h - t) ** 2).mean(dim=(1, 2)).sum()
        opt.zero_grad()
        loss.backward()
        opt.step()


CASES = {
    "reacher policy 64x64": (2000, 11, 2, (64, 64), 1000),
    "reacher inverse 100x100": (50000, 10, 2, (100, 100), 1000),
    "locomotion 256x256": (80000, 57, 8, (256, 256), 300),
}


def main() -> None:
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    for name, (n, din, dout, hidden, steps) in CASES.items():
        g = np.random.default_rng(1)
        x, y = g.normal(size=(n, din)), g.normal(size=(n, dout))
        times: dict[str, list[float]] = {"old": [], "shipped": [], "fused": [], "batched4": []}
        for _ in range(3):  # interleaved; the best of 3 of each
            for key, fn in (("old", reference_fit_regression), ("shipped", fit_regression), ("fused", fused_fit)):
                start = time.perf_counter()
                fn(x, y, hidden, steps, 1e-3, 256, np.random.default_rng(0))
                times[key].append(time.perf_counter() - start)
            start = time.perf_counter()
            batched_fit([x] * 4, [y] * 4, hidden, steps, 1e-3, 256, np.random.default_rng(0))
            times["batched4"].append((time.perf_counter() - start) / 4)
        old, shipped = min(times["old"]), min(times["shipped"])
        print(
            f"{name}: old loop {old / steps * 1e3:.3f} ms/step, shipped x{shipped / old:.2f} of it; "
            f"of the shipped: fused Adam x{min(times['fused']) / shipped:.2f}, "
            f"4 fits batched x{min(times['batched4']) / shipped:.2f} per fit",
            flush=True,
        )


if __name__ == "__main__":
    main()
