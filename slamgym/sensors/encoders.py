"""Wheel encoders: cumulative angle of each driven wheel, quantised to whole ticks.

The angle is the wheel joint's own rotation, so the count goes on while a wheel spins on a
slippery floor or a too-steep ramp: exactly what fools wheel odometry.
"""

from __future__ import annotations

import math

import numpy as np


class WheelEncoders:
    def __init__(self, ticks_per_rev: int = 4096) -> None:
        if not (isinstance(ticks_per_rev, int | np.integer) and ticks_per_rev > 0):
            raise ValueError(f"ticks_per_rev = {ticks_per_rev!r}; expected a positive integer")
        self.ticks_per_rev = int(ticks_per_rev)
        self.resolution = 2.0 * math.pi / self.ticks_per_rev  # rad per tick
        self._zero = np.zeros(2)

    def reset(self, angles: np.ndarray) -> None:
        """Counting starts at zero from the given joint angles (left, right)."""
        self._zero = np.array(angles, dtype=float)

    def read(self, angles: np.ndarray) -> np.ndarray:
        """Quantised cumulative angles (rad) since reset, float64 (2,)."""
        (a, b), (za, zb) = np.asarray(angles, dtype=float).tolist(), self._zero.tolist()
        res = self.resolution
        ta, tb = (a - za) / res, (b - zb) / res
        if not (math.isfinite(ta) and math.isfinite(tb)):  # math.floor refuses nan and inf
            return np.floor(np.array([ta, tb])) * res
        # plain floats (this runs every step): numpy's floor(...) * res, value for value
        return np.array([math.floor(ta) * res, math.floor(tb) * res])
