"""The particle set: N hypotheses of the 6-DoF pose map<-base_link, with log-weights.

Poses are kept as rotation matrices ``R`` (N,3,3) and translations ``t`` (N,3) (metres, map
frame), so propagation and the likelihood are batched matrix products; ``rpy`` reads the
(x, y, z, roll, pitch, yaw) view (ZYX Euler, radians).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


class ParticleError(ValueError):
    """A particle set was built or used with invalid values."""


class ParticleSet:
    """N weighted pose hypotheses. ``log_w`` is unnormalised; ``weights`` normalises it."""

    def __init__(self, R: np.ndarray, t: np.ndarray, log_w: np.ndarray | None = None) -> None:
        R = np.asarray(R, dtype=float)
        t = np.asarray(t, dtype=float)
        if R.ndim != 3 or R.shape[1:] != (3, 3) or t.shape != (len(R), 3) or len(R) < 1:
            raise ParticleError(
                f"particles need R (N,3,3) and t (N,3) with N >= 1, got {R.shape} and {t.shape}"
            )
        self.R, self.t = R, t
        self.log_w = np.zeros(len(R)) if log_w is None else np.asarray(log_w, dtype=float)
        if self.log_w.shape != (len(R),):
            raise ParticleError(f"log_w must have shape ({len(R)},), got {self.log_w.shape}")

    @classmethod
    def around(cls, pose: np.ndarray, n: int) -> ParticleSet:
        """``n`` equal-weight copies of the 4x4 ``pose``."""
        if not isinstance(n, (int, np.integer)) or n < 1:
            raise ParticleError(f"the particle count must be an integer >= 1, got {n!r}")
        pose = np.asarray(pose, dtype=float)
        return cls(np.repeat(pose[None, :3, :3], n, 0), np.repeat(pose[None, :3, 3], n, 0))

    @classmethod
    def from_xyzrpy(cls, xyzrpy: np.ndarray) -> ParticleSet:
        """From (N,6) rows x, y, z (m), roll, pitch, yaw (rad, ZYX)."""
        xyzrpy = np.atleast_2d(np.asarray(xyzrpy, dtype=float))
        if xyzrpy.shape[1:] != (6,):
            raise ParticleError(f"xyzrpy must be (N,6), got {xyzrpy.shape}")
        R = Rotation.from_euler("ZYX", xyzrpy[:, [5, 4, 3]]).as_matrix()
        return cls(R, xyzrpy[:, :3].copy())

    def __len__(self) -> int:
        return len(self.t)

    @property
    def weights(self) -> np.ndarray:
        """Normalised weights (N,), summing to 1."""
        w = np.exp(self.log_w - self.log_w.max())
        return w / w.sum()

    def xyzrpy(self) -> np.ndarray:
        """(N,6) x, y, z, roll, pitch, yaw."""
        ypr = Rotation.from_matrix(self.R).as_euler("ZYX")
        return np.c_[self.t, ypr[:, ::-1]]

    def best(self) -> np.ndarray:
        """4x4 pose of the highest-weight particle."""
        i = int(np.argmax(self.log_w))
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = self.R[i], self.t[i]
        return T

    def mean(self) -> np.ndarray:
        """4x4 weighted mean pose: weighted mean translation, weighted quaternion mean
        (the chordal L2 mean scipy computes)."""
        w = self.weights
        T = np.eye(4)
        T[:3, 3] = w @ self.t
        T[:3, :3] = Rotation.from_matrix(self.R).mean(weights=w).as_matrix()
        return T

    def select(self, index: np.ndarray) -> ParticleSet:
        """A new set of the particles at ``index`` (copies), with equal weights."""
        index = np.asarray(index)
        return ParticleSet(self.R[index].copy(), self.t[index].copy())
