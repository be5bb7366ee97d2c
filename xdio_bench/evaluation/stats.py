"""Aggregate statistics of scores over seeds (the rliable recommendations)."""

from __future__ import annotations

import numpy as np
from scipy import stats as _stats


def iqm(values: np.ndarray) -> float:
    """Interquartile mean: the mean of the middle 50 % (scipy's 25 %-trimmed mean)."""
    return float(_stats.trim_mean(np.asarray(values, dtype=np.float64).ravel(), 0.25))


def stratified_bootstrap_ci(
    scores: np.ndarray, statistic=iqm, n_resamples: int = 2000, confidence: float = 0.95, seed: int = 0
) -> tuple[float, float]:
    """Percentile interval of ``statistic`` under a bootstrap that resamples runs (rows: seeds)
    independently within each stratum (columns: inference tasks)."""
    scores = np.asarray(scores, dtype=np.float64)
    if scores.ndim == 1:
        scores = scores[:, None]
    rng = np.random.default_rng(seed)
    n_runs, n_strata = scores.shape
    picks = rng.integers(0, n_runs, (n_resamples, n_runs, n_strata))
    resampled = scores[picks, np.arange(n_strata)]
    if statistic is iqm:  # vectorised: the same numbers, ~60x faster than one call per resample
        values = _stats.trim_mean(resampled.reshape(n_resamples, -1), 0.25, axis=1)
    else:
        values = np.array([statistic(r) for r in resampled])
    tail = (1 - confidence) / 2 * 100
    lo, hi = np.percentile(values, [tail, 100 - tail])
    return float(lo), float(hi)


def summarise(scores: np.ndarray) -> dict[str, float]:
    """Mean ± std over seeds of the per-seed task score, and the IQM with its 95 % interval over
    all (seed, inference task) scores."""
    scores = np.asarray(scores, dtype=np.float64)
    per_seed = scores.mean(axis=1) if scores.ndim == 2 else scores
    lo, hi = stratified_bootstrap_ci(scores)
    return {
        "mean": float(per_seed.mean()),
        "std": float(per_seed.std()),
        "iqm": iqm(scores),
        "iqm_ci_low": lo,
        "iqm_ci_high": hi,
        "n_seeds": int(len(per_seed)),
    }
