"""Transform fusion, LeGO-LOAM's transformFusion (Shan and Englot, IROS 2018, sec. III-E): the
pose at scan rate from the pose mapped at a lower rate.

Mapping refines the odometry's pose of a scan into ``mapped`` (map <- scan at that scan); until
the next mapping, each new scan's pose is the mapped one composed with the odometry since:
map <- scan(k) = mapped  (odom <- scan(m))^-1  (odom <- scan(k)). The same composition predicts
the next mapping's starting pose (LeGO-LOAM's transformAssociateToMap).
"""

from __future__ import annotations

import numpy as np


class FusionError(ValueError):
    """A pose that is not 4x4 or not finite."""


def _pose(T, what: str) -> np.ndarray:
    T = np.asarray(T, dtype=np.float64)
    if T.shape != (4, 4):
        raise FusionError(f"poses must be 4x4, got {T.shape} for {what}")
    if not np.all(np.isfinite(T)):
        raise FusionError(f"{what} is not finite: {T.tolist()!r}")
    return T


class TransformFusion:
    """map <- odom correction, updated at each mapping; identity until the first."""

    def __init__(self) -> None:
        self.correction = np.eye(4)  # map <- odom

    def mapped(self, map_pose: np.ndarray, odom_pose: np.ndarray) -> None:
        """Mapping put the scan whose odometry pose is ``odom_pose`` at ``map_pose``."""
        self.correction = _pose(map_pose, "the mapped pose") @ np.linalg.inv(
            _pose(odom_pose, "the odometry pose")
        )

    def fuse(self, odom_pose: np.ndarray) -> np.ndarray:
        """map <- scan for a scan at odometry pose ``odom_pose``."""
        return self.correction @ _pose(odom_pose, "the odometry pose")
