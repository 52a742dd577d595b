"""Effective sample size and low-variance (systematic) resampling (Thrun et al.,
Probabilistic Robotics, table 4.4)."""

from __future__ import annotations

import numpy as np


class ResamplingError(ValueError):
    """Weights that cannot be resampled (empty, negative, not finite, all zero)."""


def _check(weights: np.ndarray) -> np.ndarray:
    w = np.asarray(weights, dtype=float)
    if w.ndim != 1 or len(w) == 0 or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
        raise ResamplingError(
            f"weights must be a non-empty 1-D array of finite values >= 0 with a positive "
            f"sum, got shape {w.shape} and sum {w.sum() if w.size else 'n/a'}"
        )
    return w / w.sum()


def effective_sample_size(weights: np.ndarray) -> float:
    """ESS = 1 / sum(w_i^2) of the normalised weights: N for equal weights, 1 for one."""
    w = _check(weights)
    return float(1.0 / np.sum(w * w))


def systematic_resample(weights: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Indices (N,) of the particles drawn: one random offset u ~ U[0, 1/N), then the N
    evenly spaced pointers u + k/N into the cumulative weights. Each particle i is drawn
    floor(N w_i) or ceil(N w_i) times, the lowest variance of the standard schemes."""
    w = _check(weights)
    n = len(w)
    pointers = (rng.random() + np.arange(n)) / n
    cdf = np.cumsum(w)
    cdf[-1] = 1.0  # rounding must not leave the last pointer past the end
    return np.searchsorted(cdf, pointers, side="right")
