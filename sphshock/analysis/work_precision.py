"""Work-precision analysis: power-law fits (convergence orders, cost exponents), Pareto
fronts and the cheapest setting that reaches an error."""

from __future__ import annotations

import math

import numpy as np


def power_law_fit(x, y) -> tuple[float, float, int]:
    """Slope k of log y = a + k log x by least squares over the finite positive points:
    (k, its standard error, number of points); NaN where fewer than two points (stderr
    NaN with two)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    count = int(ok.sum())
    if count < 2:
        return np.nan, np.nan, count
    lx, ly = np.log(x[ok]), np.log(y[ok])
    if np.ptp(lx) == 0:
        return np.nan, np.nan, count
    slope, intercept = np.polyfit(lx, ly, 1)
    if count < 3:
        return float(slope), np.nan, count
    residual = ly - (intercept + slope * lx)
    stderr = math.sqrt(
        float(np.sum(residual**2)) / (count - 2) / float(np.sum((lx - lx.mean()) ** 2))
    )
    return float(slope), stderr, count


def convergence_order(n_per_length, error, min_n: float = 0) -> tuple[float, float, int]:
    """The order q of error ~ n^-q fitted over n >= min_n: (q, stderr, points)."""
    n = np.asarray(n_per_length, float)
    keep = n >= min_n
    slope, stderr, count = power_law_fit(n[keep], np.asarray(error, float)[keep])
    return -slope, stderr, count


def pareto_front(cost, error) -> np.ndarray:
    """True for the points no other point beats: none is at most as costly and at most as
    wrong, and better in one. Points with a NaN are never on the front."""
    cost, error = np.asarray(cost, float), np.asarray(error, float)
    ok = np.isfinite(cost) & np.isfinite(error)
    front = np.zeros(cost.shape, dtype=bool)
    best = np.inf
    index = np.flatnonzero(ok)
    for i in index[np.lexsort((error[index], cost[index]))]:
        if error[i] < best:
            front[i] = True
            best = error[i]
    return front


def cheapest_setting(cost, error, threshold: float) -> int | None:
    """Index of the least costly point whose error is at most `threshold` (None: none is)."""
    cost, error = np.asarray(cost, float), np.asarray(error, float)
    ok = np.isfinite(cost) & np.isfinite(error) & (error <= threshold)
    if not ok.any():
        return None
    index = np.flatnonzero(ok)
    return int(index[np.lexsort((error[index], cost[index]))[0]])
