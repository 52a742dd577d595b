"""Lap bookkeeping on a scenario's route: which gate comes next, how far along, laps done.

Gates are the route's waypoints except the attempt waypoints (the ramp-30 deck, which is never
reached). A gate counts as passed when the robot comes within ``radius`` of it, or when it has
gone past the end of the segment leading to it while within ``2 * radius``: a pure-pursuit
driver cuts corners.

Detour waypoints (the ramp-30 detour, driven only when the attempt fails) are gates too, but a
robot that reaches the gate after them first (it made it over the ramp) passes them all at once.
"""

from __future__ import annotations

import math

import numpy as np


class RouteTracker:
    def __init__(
        self,
        route: tuple[tuple[float, float], ...],
        attempts: tuple[int, ...],
        laps: float,
        radius: float = 1.5,
        detours: tuple[int, ...] = (),
    ) -> None:
        if len(route) < 3:
            raise ValueError(f"a route needs >= 3 waypoints, got {len(route)}")
        if not (math.isfinite(laps) and laps > 0):
            raise ValueError(f"laps = {laps!r}; expected a positive number (fractions allowed)")
        kept = [i for i in range(len(route)) if i not in set(attempts)]
        self.points = np.asarray([route[i] for i in kept])
        self._detour = {g for g, i in enumerate(kept) if i in set(detours)}  # gate indices
        n = len(self.points)
        seg = np.linalg.norm(np.roll(self.points, -1, axis=0) - self.points, axis=1)
        self.lap_length = float(seg.sum())  # gate-to-gate polyline, without the attempt spur
        self._cum = np.concatenate(([0.0], np.cumsum(seg)))  # distance at gate i, i = 0..n
        self.radius = radius
        self.n_gates = n
        self.total_gates = max(1, math.ceil(laps * n - 1e-9))
        self.passed = 0

    @property
    def next_gate(self) -> int:
        return (self.passed + 1) % self.n_gates

    @property
    def done(self) -> bool:
        return self.passed >= self.total_gates

    @property
    def laps_completed(self) -> float:
        return self.passed / self.n_gates

    def update(self, xy: np.ndarray) -> None:
        """Advance past every gate the robot at ``xy`` has reached."""
        while not self.done:
            a = self.points[self.passed % self.n_gates]
            b = self.points[self.next_gate]
            dist = float(np.linalg.norm(xy - b))
            ab = b - a
            beyond = float(np.dot(xy - a, ab)) >= float(np.dot(ab, ab))
            if dist < self.radius or (beyond and dist < 2 * self.radius):
                self.passed += 1
            elif not self._skip_detour(xy):
                return

    def _skip_detour(self, xy: np.ndarray) -> bool:
        """Pass the detour gates ahead when the robot is at the gate after them."""
        skip = 0
        while (self.passed + 1 + skip) % self.n_gates in self._detour:
            skip += 1
        if skip == 0:
            return False
        after = self.points[(self.passed + 1 + skip) % self.n_gates]
        if float(np.linalg.norm(xy - after)) >= self.radius:
            return False
        self.passed = min(self.passed + skip + 1, self.total_gates)
        return True

    def progress_m(self, xy: np.ndarray) -> float:
        """Distance along the route since the start, counting whole laps."""
        i = self.passed % self.n_gates
        a, b = self.points[i], self.points[(i + 1) % self.n_gates]
        ab = b - a
        t = float(np.clip(np.dot(xy - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
        laps = self.passed // self.n_gates
        return laps * self.lap_length + self._cum[i] + t * float(np.linalg.norm(ab))
