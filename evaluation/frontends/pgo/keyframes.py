"""Keyframes: when to make one, and its local submap (the last few scans, deskewed and expressed
in the keyframe's base_link).

Deskewing: each LiDAR point was measured at its own firing time, while the odometry reports
base_link at the end of the revolution. The motion over the scan is taken as constant: with
M = end<-start (rotation vector w, translation t), base_link at fraction s of the scan is
end<-s = M^(1-s), to first order rotation (1-s) w and translation (1-s) t, so a point fired at s
is moved into the end frame by R((1-s) w) p + (1-s) t.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np
from kiss_icp.voxelization import voxel_down_sample
from scipy.spatial.transform import Rotation


class KeyframeError(ValueError):
    """Bad keyframe parameters or inputs."""


def voxel_down(points: np.ndarray, voxel: float) -> np.ndarray:
    """One point per ``voxel``-sized cube (kiss-icp's C++ voxeliser)."""
    if len(points) == 0:
        return np.zeros((0, 3))
    return np.asarray(voxel_down_sample(np.asarray(points, dtype=float), float(voxel)))


def deskew(points: np.ndarray, fraction: np.ndarray, motion: np.ndarray) -> np.ndarray:
    """Points (M, 3) in base_link at their firing times -> base_link at the scan's end.
    ``fraction``: (M,) 0 at the scan's start, 1 at its end; ``motion``: 4x4
    base_link_start<-base_link_end over the scan."""
    M = np.linalg.inv(motion)  # end<-start
    w = Rotation.from_matrix(M[:3, :3]).as_rotvec()
    back = (1.0 - np.asarray(fraction, dtype=float))[:, None]
    return Rotation.from_rotvec(back * w).apply(points) + back * M[:3, 3]


def moved(T_a: np.ndarray, T_b: np.ndarray) -> tuple[float, float]:
    """(translation m, rotation rad) between two poses."""
    delta = np.linalg.inv(T_a) @ T_b
    angle = math.acos(np.clip((np.trace(delta[:3, :3]) - 1) / 2, -1.0, 1.0))
    return float(np.linalg.norm(delta[:3, 3])), float(angle)


@dataclass
class Keyframe:
    """A graph node: its id, stamp (s), the odometry's odom<-base_link then, the submap
    (M, 3) in its base_link, and the distance (m) the odometry had travelled to it."""

    id: int
    stamp: float
    odom: np.ndarray
    points: np.ndarray
    path_m: float
    extra: dict = field(default_factory=dict)


class SubmapBuffer:
    """The last ``scans`` scans (deskewed, downsampled to ``voxel`` m, base_link at each end)
    with their odometry poses, assembled on demand into one keyframe's frame."""

    def __init__(self, scans: int = 5, voxel: float = 0.2, max_range: float = 30.0) -> None:
        if scans < 1:
            raise KeyframeError(f"scans = {scans!r}; expected >= 1")
        if not (voxel > 0 and max_range > 0):
            raise KeyframeError(f"voxel = {voxel!r}, max_range = {max_range!r}; expected > 0")
        self.voxel = float(voxel)
        self.max_range = float(max_range)
        self._scans: deque = deque(maxlen=int(scans))

    def add(self, points_base: np.ndarray, odom: np.ndarray) -> None:
        """A deskewed scan in base_link (end of the scan) and odom<-base_link then."""
        r = np.linalg.norm(points_base[:, :2], axis=1)
        pts = voxel_down(points_base[r < self.max_range], self.voxel)
        self._scans.append((pts, np.array(odom, dtype=float)))

    def __len__(self) -> int:
        return len(self._scans)

    def submap(self, odom_key: np.ndarray) -> np.ndarray:
        """All buffered scans in the frame whose odometry pose is ``odom_key``."""
        inv = np.linalg.inv(odom_key)
        parts = []
        for pts, odom in self._scans:
            T = inv @ odom
            parts.append(pts @ T[:3, :3].T + T[:3, 3])
        return voxel_down(np.concatenate(parts), self.voxel) if parts else np.zeros((0, 3))


class KeyframePolicy:
    """A new keyframe after ``distance`` m or ``angle`` rad of odometry motion."""

    def __init__(self, distance: float = 1.5, angle: float = math.radians(15.0)) -> None:
        if not (distance > 0 and angle > 0):
            raise KeyframeError(f"distance = {distance!r}, angle = {angle!r}; expected > 0")
        self.distance = float(distance)
        self.angle = float(angle)

    def due(self, last: np.ndarray, now: np.ndarray) -> bool:
        d, a = moved(last, now)
        return d >= self.distance or a >= self.angle


def weak_direction(normals: np.ndarray) -> tuple[float, np.ndarray]:
    """How well a submap's surfaces fix base_link's horizontal position, from its normals
    (M, 3): the eigen-decomposition of mean(n_xy n_xy^T) over the normals of walls (|n_z| < 0.7;
    the floor's and ceiling's would add only their noise). Returns (ratio, direction): the
    smaller eigenvalue over the sum (0.5 when all horizontal directions are equally constrained,
    near 0 between two parallel walls) and its unit eigenvector (3,) with z = 0, the direction
    along which scan matching can slide."""
    n = np.asarray(normals, dtype=float)
    if n.ndim != 2 or n.shape[1] != 3 or len(n) == 0:
        raise KeyframeError(f"normals of shape {n.shape}; expected (M >= 1, 3)")
    xy = n[np.abs(n[:, 2]) < 0.7, :2]
    if len(xy) == 0:
        return 0.0, np.array([1.0, 0.0, 0.0])
    vals, vecs = np.linalg.eigh(xy.T @ xy / len(xy))
    total = float(vals.sum())
    if total <= 0:
        return 0.0, np.array([1.0, 0.0, 0.0])
    return float(vals[0] / total), np.array([vecs[0, 0], vecs[1, 0], 0.0])


def ground_motion(relative: np.ndarray) -> np.ndarray:
    """A wheeled robot's relative pose with its vertical part rebuilt from its rotation.

    On the ground base_link moves along its own heading, so between two poses it travels the
    chord of an arc whose heading turns by the relative rotation: direction = the half-way
    rotation's x axis. ``relative`` (4x4, prev<-new) keeps its rotation and its x / y; its z
    becomes the chord's rise for the distance travelled along that direction (0 on a level floor,
    the climb on a ramp). For scan matchers without a floor in view, whose z would only drift."""
    T = np.array(relative, dtype=float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise KeyframeError(f"relative pose of shape {T.shape}; expected a finite 4x4")
    half = Rotation.from_rotvec(Rotation.from_matrix(T[:3, :3]).as_rotvec() / 2.0)
    chord = half.apply([1.0, 0.0, 0.0])
    along = float(T[:2, 3] @ chord[:2]) / max(float(np.hypot(*chord[:2])) ** 2, 1e-12)
    T[2, 3] = along * chord[2]
    return T


def _fit_plane(near: np.ndarray, min_points: int) -> np.ndarray | None:
    """Trimmed least-squares plane through ``near`` from the level plane at its median height:
    refitted to the points within 5, 3, then 2 cm (three times) of the last fit. Returns
    (a, b, c, d) with the normal up, or None."""
    normal, d = np.array([0.0, 0.0, 1.0]), -float(np.median(near[:, 2]))
    for threshold in (0.05, 0.03, 0.02, 0.02, 0.02):
        inliers = near[np.abs(near @ normal + d) < threshold]
        if len(inliers) < min_points:
            return None
        centre = inliers.mean(axis=0)
        normal = np.linalg.svd(inliers - centre, full_matrices=False)[2][2]
        normal = normal if normal[2] > 0 else -normal
        d = -float(normal @ centre)
    return np.array([*normal, d])


def floor_planes(
    points: np.ndarray,
    below: float = 0.05,
    radius: float = 10.0,
    max_tilt_deg: float = 20.0,
    min_points: int = 100,
    max_rmse: float = 0.01,
    max_planes: int = 3,
) -> list[np.ndarray]:
    """The ground-like planes around base_link (the floor it stands on, and e.g. the hall floor
    seen from a ramp's deck), each as plane coefficients (a, b, c, d), a x + b y + c z + d = 0
    in base_link with (a, b, c) the unit normal pointing up; the largest first.

    Candidates: ``points`` (M, 3) in base_link below ``below`` m and within ``radius`` m
    horizontally. Planes are peeled off one at a time: a trimmed least-squares fit (deterministic,
    unlike RANSAC) from the level plane at the remaining points' median height, kept when it has
    ``min_points`` inliers within 2 cm with an RMS residual below ``max_rmse`` m and a normal
    within ``max_tilt_deg`` of base_link's z; its points within 5 cm are then removed. A mixture
    (a ramp's foot with the floor, people) has a large residual and gives nothing."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise KeyframeError(f"points of shape {p.shape}; expected (M, 3)")
    near = p[(p[:, 2] < below) & (np.hypot(p[:, 0], p[:, 1]) < radius)]
    planes: list[np.ndarray] = []
    while len(planes) < max_planes and len(near) >= min_points:
        plane = _fit_plane(near, min_points)
        if plane is None:
            break
        residual = near @ plane[:3] + plane[3]
        inliers = np.abs(residual) < 0.02
        rmse = math.sqrt(float(np.mean(residual[inliers] ** 2)))
        if (
            inliers.sum() >= min_points
            and rmse <= max_rmse
            and plane[2] >= math.cos(math.radians(max_tilt_deg))
        ):
            planes.append(plane)
        near = near[np.abs(residual) >= 0.05]
    return planes
