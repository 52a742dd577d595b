"""Numpy idioms for the filter's hot paths, equal to the plain ones to the bit but faster
on its (M,3) arrays (measured on one core, 25,000 x 3 points)."""

from __future__ import annotations

import numpy as np


def floor_int(x: np.ndarray) -> np.ndarray:
    """``np.floor(x).astype(np.int64)``. Written inline on a temporary, as in
    ``np.floor(p / v).astype(...)``, it cost 4x more: the temporary is freed before the cast
    allocates, and the allocator hands the memory back to the system and faults it in again;
    here the argument is alive until the cast is done."""
    return np.floor(x).astype(np.int64)


def column_min(a: np.ndarray) -> np.ndarray:
    """``a.min(0)`` of an (M,K) array, column by column: numpy's reduction over the first axis
    of a C-ordered (M,3) array is ~10x slower than three contiguous ones."""
    return np.array([a[:, j].min() for j in range(a.shape[1])], dtype=a.dtype)


def column_max(a: np.ndarray) -> np.ndarray:
    """``a.max(0)`` of an (M,K) array, column by column (see :func:`column_min`)."""
    return np.array([a[:, j].max() for j in range(a.shape[1])], dtype=a.dtype)
