"""How far each dial level's correct map is from a linear one (docs/dials.md, "Why the dials do
not span"): per level, the ceiling's map (ground-truth, the exact or fingertip-preserving map)
applied to the expert's proxy states gives the agent state each should map to; a least-squares
affine map is fitted on those pairs and scored on the expert's inference demos. The residual
is the RMS error over the agent's body dimensions (each standardised by its own spread), as a
fraction of that spread: 0 means a linear map is the correct map. Seed 0's problem (named
protocol); a few seconds a level: `python scripts/dial_linearity.py`."""

import numpy as np

from xdio_bench.evaluation.ceilings import GroundTruthMap
from xdio_bench.evaluation.problem import build_problem
from xdio_bench.tasks import DIALS, get_task


def linear_residual(key: str, seed: int = 0) -> float:
    problem, _hidden = build_problem(get_task(key), seed=seed)
    state_map = GroundTruthMap().fit(problem, seed=seed)
    fit_x = np.concatenate([t for ts in problem.expert_proxy.values() for t in problem.expert_body(ts)])
    test_x = np.concatenate([t for ts in problem.expert_inference.values() for t in problem.expert_body(ts)])
    fit_y, test_y = state_map(fit_x.astype(np.float64)), state_map(test_x.astype(np.float64))
    scale = fit_y.std(axis=0) + 1e-12
    design = np.hstack([fit_x, np.ones((len(fit_x), 1))])
    coef, *_ = np.linalg.lstsq(design, fit_y / scale, rcond=None)
    predicted = np.hstack([test_x, np.ones((len(test_x), 1))]) @ coef
    return float(np.sqrt(np.mean((predicted - test_y / scale) ** 2)))


if __name__ == "__main__":
    for dial, levels in DIALS.items():
        print(dial + ": " + ", ".join(f"{get_task(k).key} {linear_residual(k):.3f}" for k in levels))
