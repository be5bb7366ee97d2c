"""How well the correct map preserves each domain's own distances, the premise of `gw`
(docs/results_analysis.md, "The methods that came after the paper"): per task, every expert proxy
trajectory is thinned and standardised as `baselines/gw.py` does, sent through the ceiling's map
(ground-truth), and the agent-side trajectory standardised by the agent's proxy moments; the
figure is the median over trajectories of the Pearson correlation between the two
within-trajectory distance matrices, each scaled to a maximum of 1 (what GW compares). 1 means
the correct coupling is also GW's optimum up to scale; the lower, the less GW's objective points
at the right pairs. Seed 0's problem; a few seconds a task:
`python scripts/distance_preservation.py [TASK ...]` (default: the ranked arm tasks and every
dial level).

With `--couplings` it also solves GW's couplings as `gw` does (3 random trajectory pairs per proxy
task, drawn from gw's own seed stream; about 25 s a task) and prints what they get right: the median correlation of each
expert state's time index with its barycentre's on the agent trajectory (1: the order kept; < 0:
reversed, the count given), and the median RMS distance of the barycentres from the correct
states, in agent standard deviations (nonzero even for a perfect coupling: the two trajectories
are different demos)."""

import sys

import numpy as np
from scipy.spatial.distance import pdist

from xdio_baselines.gw import GWConfig, barycentres, gw_coupling, thin
from xdio_bench.evaluation.ceilings import GroundTruthMap
from xdio_bench.evaluation.problem import build_problem
from xdio_bench.references import proxy_moments
from xdio_bench.seeding import SALT_GW, stream
from xdio_bench.tasks import DIALS, get_task

ARM_TASKS = ["D-R2R", "V-R2R", "V-R2W", "VC-R2R", "VC-R2W", "M-R2R"]


def seed_problem(key: str, seed: int):
    """The task's problem at ``seed``, its correct map and each domain's proxy moments."""
    problem, _hidden = build_problem(get_task(key), seed=seed)
    state_map = GroundTruthMap().fit(problem, seed=seed)
    expert = proxy_moments(problem.expert_proxy, problem.expert_structure.body)
    agent = proxy_moments(problem.agent_proxy, problem.agent_structure.body)
    return problem, state_map, expert, agent


def distance_correlation(setup) -> float:
    problem, state_map, (mean_e, std_e), (mean_a, std_a) = setup
    max_states = GWConfig().max_states
    correlations = []
    for split in problem.proxy_splits:
        for trajectory in problem.expert_body(problem.expert_proxy[split]):
            x = thin(np.asarray(trajectory, np.float64), max_states)
            y = (state_map(x) - mean_a) / std_a
            d_e, d_a = pdist((x - mean_e) / std_e), pdist(y)
            correlations.append(np.corrcoef(d_e / d_e.max(), d_a / d_a.max())[0, 1])
    return float(np.median(correlations))


def coupling_quality(setup, seed: int = 0, pairs_per_task: int = 3) -> tuple[float, int, int, float]:
    """(median time-index correlation, couplings reversed, couplings, median pair error)."""
    problem, state_map, (mean_e, std_e), (mean_a, std_a) = setup
    cfg, rng = GWConfig(), stream(seed, SALT_GW)
    correlations, errors = [], []
    for split in problem.proxy_splits:
        experts = problem.expert_body(problem.expert_proxy[split])
        agents = problem.agent_body(problem.agent_proxy[split])
        for _ in range(pairs_per_task):
            x = thin(np.asarray(experts[rng.integers(len(experts))], np.float64), cfg.max_states)
            y = thin(np.asarray(agents[rng.integers(len(agents))], np.float64), cfg.max_states)
            coupling = gw_coupling((x - mean_e) / std_e, (y - mean_a) / std_a, cfg)
            # the barycentre of each expert state: its agent state and, last column, its time
            projected = barycentres(coupling, np.column_stack([y, np.linspace(0, 1, len(y))]))
            kept = np.isfinite(projected).all(1)
            correlations.append(np.corrcoef(np.linspace(0, 1, len(x))[kept], projected[kept, -1])[0, 1])
            errors.append(np.sqrt(np.mean(((projected[kept, :-1] - state_map(x)[kept]) / std_a) ** 2)))
    reversed_ = sum(c < 0 for c in correlations)
    return float(np.median(correlations)), reversed_, len(correlations), float(np.median(errors))


if __name__ == "__main__":
    couplings = "--couplings" in sys.argv
    keys = [a for a in sys.argv[1:] if a != "--couplings"]
    keys = keys or ARM_TASKS + [k for levels in DIALS.values() for k in levels]
    for key in keys:
        setup = seed_problem(key, seed=0)
        line = f"{get_task(key).key:<12} {distance_correlation(setup):.3f}"
        if couplings:
            order, reversed_, n, error = coupling_quality(setup, seed=0)
            line += f"   time order {order:.3f} ({reversed_} of {n} reversed), pair error {error:.2f}"
        print(line)
