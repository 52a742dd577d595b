"""Keyframes and their pose graph, LeGO-LOAM's saveKeyFramesAndFactor (Shan and Englot, IROS 2018,
sec. III-E): a mapped scan becomes a keyframe when it is at least 0.3 m from the last keyframe;
each keyframe is a Pose3 node in iSAM2 (``pgo.graph.PoseGraph``), linked to the previous one by
the relative pose of their mapped poses, and its corner, surface and outlier clouds (scan frame,
voxelised) are stored for the local map and loop closure.

Noise as LeGO-LOAM's: variances 1e-6 on the prior and on rotation, 1e-8 on the horizontal
translation and 1e-6 on the vertical (sigmas 1e-3 rad, 1e-4 m, 1e-3 m): the between factors
repeat scan-to-map results, and only a loop closure moves the graph.

iSAM2 eliminates by QR here: with these sigmas, GTSAM's default Cholesky declared the chain
"indeterminate" after ~200 keyframes (214 on SymmetricCorridor, seed 0) though it is well posed
(docs/lego_loam.md). A mapped pose that is not finite is refused before it reaches the graph.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from slamgym.evaluation.frontends.pgo.graph import PoseGraph

KEYFRAME_DISTANCE = 0.3  # m
# gtsam's tangent order: rotation xyz (rad), translation xyz (m)
ODOMETRY_SIGMAS = (1e-3, 1e-3, 1e-3, 1e-4, 1e-4, 1e-3)
PRIOR_SIGMAS = (1e-3,) * 6


class KeyframeError(ValueError):
    """A cloud or pose of the wrong shape, or a pose that is not finite."""


@dataclass
class Keyframe:
    """Clouds (N, 3) in the keyframe's scan frame; ``time`` s."""

    corners: np.ndarray
    surfaces: np.ndarray
    outliers: np.ndarray
    time: float


def due(last_position: np.ndarray | None, position: np.ndarray, distance: float) -> bool:
    """A new keyframe: none yet, or ``distance`` m or more (3-D) from the last one."""
    if last_position is None:
        return True
    return float(np.linalg.norm(np.asarray(position) - np.asarray(last_position))) >= distance


class KeyframeGraph:
    """The keyframes with their iSAM2-optimised poses (map <- scan, 4x4)."""

    def __init__(self, distance: float = KEYFRAME_DISTANCE) -> None:
        if not distance > 0:
            raise KeyframeError(f"keyframe distance must be > 0 m, got {distance!r}")
        self.distance = float(distance)
        self.graph = PoseGraph(factorization="QR")
        self.frames: list[Keyframe] = []
        self.poses = np.zeros((0, 4, 4))

    def __len__(self) -> int:
        return len(self.frames)

    @property
    def positions(self) -> np.ndarray:
        return self.poses[:, :3, 3]

    def consider(self, pose: np.ndarray, frame: Keyframe) -> bool:
        """Add ``frame`` at the mapped ``pose`` if it is due; True if it was added. The pose
        to carry on from is then ``self.poses[-1]`` (the graph's estimate)."""
        pose = np.asarray(pose, dtype=np.float64)
        if pose.shape != (4, 4):
            raise KeyframeError(f"pose must be 4x4, got {pose.shape}")
        if not np.all(np.isfinite(pose)):
            raise KeyframeError(f"the mapped pose is not finite: {pose.tolist()!r}")
        last = self.positions[-1] if len(self) else None
        if not due(last, pose[:3, 3], self.distance):
            return False
        if not len(self):
            self.graph.add_first(pose, PRIOR_SIGMAS)
        else:
            # from the last keyframe's estimate, as LeGO-LOAM's transformLast
            rel = np.linalg.inv(self.poses[-1]) @ pose
            self.graph.add_next(rel, ODOMETRY_SIGMAS)
        self.frames.append(frame)
        self.poses = self.graph.poses()
        return True

    def add_loop(self, i: int, j: int, T_i_j: np.ndarray, variance: float) -> None:
        """A loop closure between keyframes i and j (base i <- j) with LeGO-LOAM's noise: the
        ICP fitness score as the variance of all six components."""
        sigma = float(np.sqrt(max(variance, 1e-12)))
        self.graph.add_loop(i, j, T_i_j, (sigma,) * 6)
        self.poses = self.graph.poses()
