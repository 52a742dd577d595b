"""Pedestrians walking closed loops at constant speed, as kinematic (mocap) bodies."""

from __future__ import annotations

import numpy as np
from numba import njit

from slamgym.envs.scenarios.base import PedestrianLoop
from slamgym.transforms import yaw_quat


class Pedestrians:
    """Positions and headings of every walker at time t (one compiled loop over walkers)."""

    def __init__(self, loops: tuple[PedestrianLoop, ...]) -> None:
        self.loops = loops
        # per walker and loop segment [x, y, dx, dy, length, cum, qw, qx, qy, qz, yaw], the row
        # after the last holding the loop's length in ``cum``; per walker [phase, speed, segments]
        most = max((len(loop.waypoints) for loop in loops), default=0)
        self._table = np.zeros((len(loops), most + 1, 11))
        self._walk = np.zeros((len(loops), 3))
        for i, loop in enumerate(loops):
            pts = np.asarray(loop.waypoints, dtype=float)
            if len(pts) < 2 or loop.speed <= 0:
                raise ValueError(f"pedestrian loop {loop!r}: needs >= 2 waypoints and speed > 0")
            seg = np.roll(pts, -1, axis=0) - pts
            length = np.linalg.norm(seg, axis=1)
            yaw = [float(np.arctan2(dy, dx)) for dx, dy in seg]  # heading on each segment
            n = len(pts)
            row = self._table[i]
            row[:n, 0:2] = pts
            row[:n, 2:4] = seg
            row[:n, 4] = length
            row[: n + 1, 5] = np.concatenate(([0.0], np.cumsum(length)))
            row[:n, 6:10] = [yaw_quat(a) for a in yaw]  # the body's orientation on a segment
            row[:n, 10] = yaw
            self._walk[i] = (loop.phase_m, loop.speed, n)
        self._all = np.arange(len(loops))
        self._segment = np.zeros(len(loops), dtype=np.intp)  # place()'s scratch

    def __len__(self) -> int:
        return len(self.loops)

    @property
    def nominal_walks(self) -> tuple[tuple[float, float, float], ...]:
        """Every walker's (phase m, speed m/s, loop length m) as its scenario gives them."""
        return tuple(
            (loop.phase_m, loop.speed, float(self._table[i, int(self._walk[i, 2]), 5]))
            for i, loop in enumerate(self.loops)
        )

    def set_walks(self, phases_m, speeds) -> None:
        """Start walker i ``phases_m[i]`` metres along its loop at t = 0, walking at
        ``speeds[i]`` m/s (one episode's people; see :mod:`slamgym.envs.variation`)."""
        phases = np.asarray(phases_m, dtype=float)
        speed = np.asarray(speeds, dtype=float)
        n = len(self.loops)
        if phases.shape != (n,) or speed.shape != (n,):
            raise ValueError(f"set_walks: expected {n} phases and {n} speeds")
        if not (np.isfinite(phases).all() and np.isfinite(speed).all() and (speed > 0).all()):
            raise ValueError(
                f"set_walks: phases {phases} m, speeds {speed} m/s; expected "
                "finite phases and speeds > 0"
            )
        self._walk[:, 0] = phases
        self._walk[:, 1] = speed

    def poses(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(xy (N,2), yaw (N,)) of every pedestrian at time t."""
        n = len(self.loops)
        pos, quat, segment = np.zeros((n, 3)), np.zeros((n, 4)), np.zeros(n, dtype=np.intp)
        _place(float(t), self._table, self._walk, pos, quat, self._all, segment)
        return pos[:, :2], self._table[self._all, segment, 10]

    def place(
        self, t: float, mocap_pos: np.ndarray, mocap_quat: np.ndarray, rows: np.ndarray
    ) -> None:
        """Write every walker's pose at time t into ``mocap_pos[rows[i], :2]`` and
        ``mocap_quat[rows[i]]`` (:func:`~slamgym.transforms.yaw_quat` of its heading), as
        SlamEnv places them every 5 ms."""
        _place(float(t), self._table, self._walk, mocap_pos, mocap_quat, rows, self._segment)


@njit(cache=True, nogil=True)
def _place(t, table, walk, mocap_pos, mocap_quat, rows, segment):
    """Every walker's position (x, y) and quaternion at time t into the rows ``rows`` of
    ``mocap_pos`` and ``mocap_quat``, and the index of the loop segment it is on into
    ``segment``."""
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
        segment[i] = k
