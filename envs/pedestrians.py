"""Pedestrians walking closed loops at constant speed, as kinematic (mocap) bodies."""

from __future__ import annotations

import bisect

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
            cum = np.concatenate(([0.0], np.cumsum(length)))
            yaw = [float(np.arctan2(dy, dx)) for dx, dy in seg]  # heading on each segment
            # plain floats and lists: poses() runs every step, on a handful of walkers
            self._paths.append((pts.tolist(), seg.tolist(), length.tolist(), cum.tolist(), yaw))

    def __len__(self) -> int:
        return len(self.loops)

    def poses(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(xy (N,2), yaw (N,)) of every pedestrian at time t."""
        xy, yaw = [], []
        for loop, (pts, seg, length, cum, heading) in zip(self.loops, self._paths):
            s = (loop.phase_m + loop.speed * t) % cum[-1]
            k = bisect.bisect_right(cum, s) - 1  # the segment holding arc length s
            f = (s - cum[k]) / length[k]
            xy.append((pts[k][0] + seg[k][0] * f, pts[k][1] + seg[k][1] * f))
            yaw.append(heading[k])
        return np.array(xy).reshape(-1, 2), np.array(yaw)
