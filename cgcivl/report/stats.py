"""Aggregate statistics over runs (Agarwal et al., 2021): the interquartile mean, stratified-bootstrap
percentile intervals, the probability of improvement and run-score distributions (performance profiles).

Written here rather than taken from rliable, the paper's reference implementation: rliable 1.2.0 (its
newest release) requires arch < 8, and arch 7.2 (the newest it allows) fails on import under the locked
pandas 3.1 (`TypeError: deprecate_kwarg() missing 1 required positional argument`). The definitions follow
rliable's and tests/test_stats.py checks them against rliable wherever it can be imported.

A stratum is a dataset (rliable's "task"): resampling draws, within each dataset, as many runs as it has,
with replacement, and keeps the datasets themselves. Strata are lists of arrays, so datasets may have
different numbers of runs (a failed run under --keep-going leaves one short).
"""
from __future__ import annotations

import numpy as np

LEVEL = 0.95


def _arrays(strata, what: str) -> list[np.ndarray]:
    arrays = [np.asarray(s, np.float64).ravel() for s in strata]
    if not arrays or any(len(a) == 0 for a in arrays):
        raise ValueError(f"{what} needs at least one stratum and no empty stratum, got sizes "
                         f"{[len(a) for a in arrays]}")
    return arrays


def _percentiles(samples: np.ndarray, level: float) -> tuple[np.ndarray, np.ndarray]:
    tail = 100 * (1 - level) / 2
    lo, hi = np.percentile(samples, [tail, 100 - tail], axis=0)
    return lo, hi


def _resample(rng: np.random.Generator, strata: list[np.ndarray], reps: int) -> list[np.ndarray]:
    """Each stratum resampled `reps` times: a (reps, n_runs) array per stratum."""
    return [s[rng.integers(0, len(s), (reps, len(s)))] for s in strata]


def iqm(scores) -> float:
    """Interquartile mean: the mean of the scores left after removing the lowest and highest 25%
    (int(0.25 * n) from each end, as scipy.stats.trim_mean and rliable do)."""
    x = np.sort(np.asarray(scores, np.float64).ravel())
    cut = int(0.25 * len(x))
    return float(x[cut:len(x) - cut].mean())


def stratified_bootstrap_ci(strata, statistic=iqm, reps: int = 2000, level: float = LEVEL,
                            seed: int = 0) -> tuple[float, float]:
    """Percentile interval of `statistic` over `reps` resamples that draw, within each stratum (a
    dataset's runs), as many runs as it has, with replacement; the strata themselves are kept."""
    strata = _arrays(strata, "stratified_bootstrap_ci")
    pooled = np.concatenate(_resample(np.random.default_rng(seed), strata, reps), axis=1)  # (reps, runs)
    lo, hi = _percentiles(np.array([statistic(sample) for sample in pooled]), level)
    return float(lo), float(hi)


def _improvement(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """P(X > Y) on one task from samples along the last axis: the Mann-Whitney U statistic over all
    n_x * n_y pairs, a tie counting one half (rliable's per-task probability)."""
    diff = x[..., :, None] - y[..., None, :]
    return ((diff > 0) + 0.5 * (diff == 0)).mean(axis=(-2, -1))


def probability_of_improvement(x_strata, y_strata, reps: int = 2000, level: float = LEVEL,
                               seed: int = 0) -> tuple[float, float, float]:
    """rliable's average probability of improvement of X over Y: the mean over tasks of P(X_t > Y_t),
    with a percentile interval over `reps` resamples of each method's runs within each task, the two
    methods resampled independently. `x_strata[t]` and `y_strata[t]` are the two methods' runs on task
    t. Returns (point, low, high)."""
    xs, ys = _arrays(x_strata, "probability_of_improvement (X)"), _arrays(y_strata, "probability_of_improvement (Y)")
    if len(xs) != len(ys):
        raise ValueError(f"probability_of_improvement needs the same tasks for both methods, got {len(xs)} "
                         f"and {len(ys)}")
    point = float(np.mean([_improvement(x, y) for x, y in zip(xs, ys)]))
    rng = np.random.default_rng(seed)
    per_task = [_improvement(bx, by) for bx, by in zip(_resample(rng, xs, reps), _resample(rng, ys, reps))]
    lo, hi = _percentiles(np.mean(per_task, axis=0), level)
    return point, float(lo), float(hi)


def score_distribution(strata, taus, reps: int = 2000, level: float = LEVEL, seed: int = 0):
    """rliable's run-score distribution (a performance profile): for each threshold tau, the fraction of
    all runs whose score is above tau, with a stratified-bootstrap percentile interval.
    Returns (profile, low, high), arrays of len(taus)."""
    strata = _arrays(strata, "score_distribution")
    taus = np.asarray(taus, np.float64)
    profile = (np.concatenate(strata)[:, None] > taus).mean(axis=0)
    pooled = np.concatenate(_resample(np.random.default_rng(seed), strata, reps), axis=1)
    lo, hi = _percentiles((pooled[:, :, None] > taus).mean(axis=1), level)
    return profile, lo, hi
