"""Pedestrians walking closed loops at constant speed, as kinematic (mocap) bodies."""

from __future__ import annotations

import bisect

import numpy as np
from numba import njit

from slamgym.envs.scenarios.base import PedestrianLoop
from slamgym.transforms import yaw_quat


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
            quat = [yaw_quat(a).tolist() for a in yaw]  # the body's orientation on each segment
            # plain floats and lists: these run every step, on a handful of walkers
            self._paths.append(
                (pts.tolist(), seg.tolist(), length.tolist(), cum.tolist(), yaw, quat)
            )
        # the same paths as one table for the compiled :meth:`place`: per walker and segment
        # [x, y, dx, dy, length, cum, qw, qx, qy, qz], the row after the last holding the loop's
        # length in ``cum``; and per walker [phase, speed, segments]
        most = max((len(loop.waypoints) for loop in loops), default=0)
        self._table = np.zeros((len(loops), most + 1, 10))
        self._walk = np.zeros((len(loops), 3))
        for i, (loop, (pts, seg, length, cum, _, quat)) in enumerate(zip(loops, self._paths)):
            n = len(pts)
            self._table[i, :n, 0:2] = pts
            self._table[i, :n, 2:4] = seg
            self._table[i, :n, 4] = length
            self._table[i, : n + 1, 5] = cum
            self._table[i, :n, 6:10] = quat
            self._walk[i] = (loop.phase_m, loop.speed, n)

    def __len__(self) -> int:
        return len(self.loops)

    def poses(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(xy (N,2), yaw (N,)) of every pedestrian at time t."""
        xy, k = self._locate(t)
        yaw = [path[4][i] for path, i in zip(self._paths, k)]
        return np.array(xy).reshape(-1, 2), np.array(yaw)

    def mocap(self, t: float) -> tuple[list, list]:
        """(xy, quaternion) of every pedestrian at time t as lists: N (x, y) and N (w, x, y, z),
        the quaternion being :func:`~slamgym.transforms.yaw_quat` of its heading."""
        xy, k = self._locate(t)
        return xy, [path[5][i] for path, i in zip(self._paths, k)]

    def place(
        self, t: float, mocap_pos: np.ndarray, mocap_quat: np.ndarray, rows: np.ndarray
    ) -> None:
        """Write every walker's :meth:`mocap` pose at time t into ``mocap_pos[rows[i], :2]`` and
        ``mocap_quat[rows[i]]`` (the same values; compiled, as SlamEnv places them every 5 ms)."""
        _place(float(t), self._table, self._walk, mocap_pos, mocap_quat, rows)

    def _locate(self, t: float) -> tuple[list, list]:
        """Every walker's (x, y) at time t and the index of the loop segment it is on."""
        xy, segment = [], []
        for loop, (pts, seg, length, cum, _, _) in zip(self.loops, self._paths):
            s = (loop.phase_m + loop.speed * t) % cum[-1]
            k = bisect.bisect_right(cum, s) - 1  # the segment holding arc length s
            f = (s - cum[k]) / length[k]
            xy.append((pts[k][0] + seg[k][0] * f, pts[k][1] + seg[k][1] * f))
            segment.append(k)
        return xy, segment


@njit(cache=True, nogil=True)
def _place(t, table, walk, mocap_pos, mocap_quat, rows):
    """:meth:`Pedestrians._locate` for every walker, written into the mocap arrays."""
    for i in range(walk.shape[0]):
        n = int(walk[i, 2])
        s = (walk[i, 0] + walk[i, 1] * t) % table[i, n, 5]
        k = 0  # the segment holding arc length s: bisect_right(cum, s) - 1
        while k + 1 <= n and table[i, k + 1, 5] <= s:
            k += 1
        row = table[i, k]
        f = (s - row[5]) / row[4]
        mocap_pos[rows[i], 0] = row[0] + row[2] * f
        mocap_pos[rows[i], 1] = row[1] + row[3] * f
        for j in range(4):
            mocap_quat[rows[i], j] = row[6 + j]
