"""Deskew: every point into the scan frame at the *end* of its revolution.

A point fired at fraction ``s`` (0..1) of the revolution was measured in the frame the sensor
had then. Two models of the sensor's motion during the revolution:

* ``constant_motion``: the scan-to-scan motion ``T`` = [R | t] = end(k-1) <- end(k) (one
  period) repeated at constant rate, interpolated in the scan's start frame (= end(k-1)) as
  LeGO-LOAM's ``TransformToStart`` does: start <- s ~ [Exp(s w) | s t], w = Log(R); so
  end(k) <- s = T^-1 (start <- s): p_end = R^T (Exp(s w) p + (s - 1) t);
* IMU rotation (seed eq. 3.9): ``ImuRotation`` integrates the gyro over the revolution,
  R(t) = R(t_k) Exp(w_k (t - t_k)) between samples (zero-order hold, the seed's eq. 3.8 in
  rotation-matrix form), and rotates each point by R(t_end)^T R(t_p). Only rotation: the
  translation during the revolution still has to come from a motion model (``translation``,
  interpolated as above).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


class DeskewError(ValueError):
    """Inputs of the wrong shape or time base."""


def _rodrigues(rotvec: np.ndarray) -> np.ndarray:
    """(N, 3) rotation vectors -> (N, 3, 3) matrices."""
    return Rotation.from_rotvec(rotvec).as_matrix()


def constant_motion(xyz: np.ndarray, fraction: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Points (N, 3) fired at ``fraction`` (N,) into the end frame, sensor moving by ``T``
    (4x4 end(k-1) <- end(k)) per revolution."""
    s = np.asarray(fraction, dtype=np.float64)[:, None]
    w = Rotation.from_matrix(T[:3, :3]).as_rotvec()
    at_s = np.einsum("nij,nj->ni", _rodrigues(s * w), xyz) + (s - 1.0) * T[:3, 3]
    return at_s @ T[:3, :3]  # R^T applied to each row


class ImuRotation:
    """The rotation of the scan frame over one revolution, from the gyro.

    ``gyro`` (K, 3) rad/s in the scan frame, sample k taken at ``k * dt`` s after the scan
    started and held until the next one; ``period`` s. ``at(fraction)`` gives R(t) (N, 3, 3),
    scan-start frame <- frame at t; ``end`` is R(period); ``to_end(xyz, fraction)`` applies
    R(period)^T R(t_p) (eq. 3.9), plus R(period)^T (s - 1) ``translation`` when given (the
    scan's translation, start frame, from a motion model).
    """

    def __init__(self, gyro: np.ndarray, dt: float, period: float) -> None:
        gyro = np.asarray(gyro, dtype=np.float64)
        if gyro.ndim != 2 or gyro.shape[1] != 3 or len(gyro) == 0:
            raise DeskewError(f"gyro must have shape (K, 3) with K >= 1, got {gyro.shape}")
        if not (dt > 0 and period > 0):
            raise DeskewError(f"dt and period must be > 0 s, got {dt!r}, {period!r}")
        self.gyro, self.dt, self.period = gyro, float(dt), float(period)
        steps = _rodrigues(gyro * dt)
        knots = [np.eye(3)]
        for S in steps:
            knots.append(knots[-1] @ S)
        self.knots = np.array(knots)  # R(k dt), k = 0..K
        self.end = self.at(np.array([1.0]))[0]

    def at(self, fraction: np.ndarray) -> np.ndarray:
        t = np.asarray(fraction, dtype=np.float64) * self.period
        k = np.clip(np.floor(t / self.dt).astype(np.int64), 0, len(self.gyro) - 1)
        tau = t - k * self.dt  # past the last sample the rate is held
        return self.knots[k] @ _rodrigues(self.gyro[k] * tau[:, None])

    def to_end(
        self, xyz: np.ndarray, fraction: np.ndarray, translation: np.ndarray | None = None
    ) -> np.ndarray:
        at_s = np.einsum("nij,nj->ni", self.at(fraction), xyz)
        if translation is not None:
            at_s += (np.asarray(fraction, dtype=np.float64) - 1.0)[:, None] * translation
        return at_s @ self.end
