"""Aggregate statistics over runs (Agarwal et al., 2021): interquartile mean and stratified-bootstrap
confidence intervals, written once here and tested against hand computations."""
from __future__ import annotations

import numpy as np


def iqm(scores) -> float:
    """Interquartile mean: the mean of the scores left after removing the lowest and highest 25%
    (int(0.25 * n) from each end, as scipy.stats.trim_mean and rliable do)."""
    x = np.sort(np.asarray(scores, np.float64).ravel())
    cut = int(0.25 * len(x))
    return float(x[cut:len(x) - cut].mean())


def stratified_bootstrap_ci(strata, statistic=iqm, reps: int = 2000, level: float = 0.95,
                            seed: int = 0) -> tuple[float, float]:
    """Percentile interval of `statistic` over `reps` resamples that draw, within each stratum (a
    dataset's runs), as many runs as it has, with replacement; the strata themselves are kept."""
    strata = [np.asarray(s, np.float64).ravel() for s in strata if len(s)]
    if not strata:
        raise ValueError("stratified_bootstrap_ci needs at least one non-empty stratum")
    rng = np.random.default_rng(seed)
    stats = np.empty(reps)
    for r in range(reps):
        stats[r] = statistic(np.concatenate([s[rng.integers(0, len(s), len(s))] for s in strata]))
    tail = 100 * (1 - level) / 2
    lo, hi = np.percentile(stats, [tail, 100 - tail])
    return float(lo), float(hi)
