"""Pedestrians walking closed loops at constant speed, as kinematic (mocap) bodies."""

from __future__ import annotations

import numpy as np

from slamgym.envs.scenarios.base import PedestrianLoop


class Pedestrians:
    """Positions and headings of every walker at time t (vectorised over walkers)."""

    def __init__(self, loops: tuple[PedestrianLoop, ...]) -> None:
        self.loops = loops
        self._paths = []
        for loop in loops:
            pts = np.asarray(loop.waypoints, dtype=float)
            if len(pts) < 2 or loop.speed <= 0:
                raise ValueError(f"pedestrian loop {loop!r}: needs >= 2 waypoints and speed > 0")
            seg = np.roll(pts, -1, axis=0) - pts
            length = np.linalg.norm(seg, axis=1)
            self._paths.append((pts, seg, length, np.concatenate(([0.0], np.cumsum(length)))))

    def __len__(self) -> int:
        return len(self.loops)

    def poses(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(xy (N,2), yaw (N,)) of every pedestrian at time t."""
        xy = np.zeros((len(self.loops), 2))
        yaw = np.zeros(len(self.loops))
        for i, (loop, (pts, seg, length, cum)) in enumerate(zip(self.loops, self._paths)):
            s = (loop.phase_m + loop.speed * t) % cum[-1]
            k = int(np.searchsorted(cum, s, side="right") - 1)
            xy[i] = pts[k] + seg[k] * ((s - cum[k]) / length[k])
            yaw[i] = np.arctan2(seg[k, 1], seg[k, 0])
        return xy, yaw
