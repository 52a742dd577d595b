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
        self._zero = (0.0, 0.0)

    def reset(self, angles: np.ndarray) -> None:
        """Counting starts at zero from the given joint angles (left, right)."""
        za, zb = np.array(angles, dtype=float).tolist()
        self._zero = (za, zb)

    def read(self, angles: np.ndarray) -> np.ndarray:
        """Quantised cumulative angles (rad) since reset, float64 (2,)."""
        a, b = np.asarray(angles, dtype=float).tolist()
        return np.array(self.read_pair(a, b))

    def read_pair(self, a: float, b: float) -> tuple[float, float]:
        """:meth:`read` of the joint angles ``a``, ``b`` (rad) as plain floats: NavigateEnv's
        step. numpy's ``floor(...) * resolution``, value for value, NaN and inf kept."""
        (za, zb), res = self._zero, self.resolution
        ta, tb = (a - za) / res, (b - zb) / res
        # math.floor refuses nan and inf, which numpy's floor keeps
        fa = math.floor(ta) if math.isfinite(ta) else ta
        fb = math.floor(tb) if math.isfinite(tb) else tb
        return fa * res, fb * res
