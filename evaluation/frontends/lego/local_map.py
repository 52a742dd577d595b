"""The local map, LeGO-LOAM's extractSurroundingKeyFrames (Shan and Englot, IROS 2018, sec. III-E,
without its loop-closure "recent keyframes" variant): the keyframes within 50 m of the robot,
one per 1 m cell of keyframe positions, their corner clouds merged and voxelised at 0.2 m, their
surface and outlier clouds merged and voxelised at 0.4 m, in the map frame.

Which keyframe stands for a cell: the oldest (LeGO-LOAM voxel-filters the key poses and takes
the averaged index). The oldest makes a second pass register against the first pass's map,
not against the drift accumulated since.

Cost: the merged map changes only when the set of cells does. A new cell's keyframe is merged
into the voxelised map incrementally; a keyframe leaving the radius, or a loop closure moving
the poses, rebuilds it from the keyframes' own clouds.
"""

from __future__ import annotations

import numpy as np

from slamgym.evaluation.frontends.lego.keyframes import KeyframeGraph
from slamgym.evaluation.frontends.lego.scan_to_map import LocalMap

RADIUS = 50.0  # m
POSE_CELL = 1.0  # m
CORNER_VOXEL = 0.2  # m
SURFACE_VOXEL = 0.4  # m


def voxel_down(points: np.ndarray, voxel: float) -> np.ndarray:
    """Centroid of the points in each ``voxel`` m cube of a grid fixed at the origin (PCL's
    VoxelGrid, as LeGO-LOAM). On a fixed grid a centroid stays in its cube, so voxelising the
    voxelised map again with new points keeps the old cells (the incremental build)."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if len(points) == 0:
        return points
    cell = np.floor(points / voxel).astype(np.int64) + (1 << 20)  # +-100 km at 0.1 m
    key = (cell[:, 0] << 42) | (cell[:, 1] << 21) | cell[:, 2]
    _, inverse, counts = np.unique(key, return_inverse=True, return_counts=True)
    out = np.zeros((len(counts), 3))
    for axis in range(3):
        out[:, axis] = np.bincount(inverse, weights=points[:, axis], minlength=len(counts))
    return out / counts[:, None]


def _transform(T: np.ndarray, p: np.ndarray) -> np.ndarray:
    return p @ T[:3, :3].T + T[:3, 3]


class SurroundingMap:
    """Builds the :class:`LocalMap` around a position from a :class:`KeyframeGraph`."""

    def __init__(
        self,
        keyframes: KeyframeGraph,
        radius: float = RADIUS,
        pose_cell: float = POSE_CELL,
        corner_voxel: float = CORNER_VOXEL,
        surface_voxel: float = SURFACE_VOXEL,
    ) -> None:
        self.keyframes = keyframes
        self.radius, self.pose_cell = float(radius), float(pose_cell)
        self.corner_voxel, self.surface_voxel = float(corner_voxel), float(surface_voxel)
        self._cells: dict[tuple[int, int, int], int] = {}  # cell -> oldest keyframe
        self._indexed = 0  # keyframes entered into _cells
        self._members: frozenset[int] = frozenset()
        self._map = LocalMap(np.zeros((0, 3)), np.zeros((0, 3)))
        self._poses_version = 0
        self._built_version = -1

    def poses_changed(self) -> None:
        """The keyframe poses moved (a loop closure): re-index the cells, rebuild the map."""
        self._cells.clear()
        self._indexed = 0
        self._poses_version += 1

    def _index(self) -> None:
        pos = self.keyframes.positions
        for k in range(self._indexed, len(pos)):
            cell = tuple(np.floor(pos[k] / self.pose_cell).astype(int))
            self._cells.setdefault(cell, k)
        self._indexed = len(pos)

    def members(self, position: np.ndarray) -> frozenset[int]:
        """The keyframes the map around ``position`` is made of."""
        self._index()
        if not self._cells:
            return frozenset()
        ids = np.fromiter(self._cells.values(), dtype=int)
        d = np.linalg.norm(self.keyframes.positions[ids] - np.asarray(position), axis=1)
        return frozenset(ids[d <= self.radius].tolist())

    def _clouds(self, ids) -> tuple[np.ndarray, np.ndarray]:
        poses, frames = self.keyframes.poses, self.keyframes.frames
        corners = [_transform(poses[k], frames[k].corners) for k in ids]
        surfaces = [
            _transform(poses[k], np.r_[frames[k].surfaces, frames[k].outliers]) for k in ids
        ]
        empty = np.zeros((0, 3))
        return np.concatenate([empty, *corners]), np.concatenate([empty, *surfaces])

    def build(self, position: np.ndarray) -> LocalMap:
        """The local map around ``position`` (map frame)."""
        members = self.members(position)
        if members == self._members and self._built_version == self._poses_version:
            return self._map
        added = members - self._members
        if self._built_version == self._poses_version and self._members <= members:
            c, s = self._clouds(sorted(added))
            c = np.r_[self._map.corners, c]
            s = np.r_[self._map.surfaces, s]
        else:
            c, s = self._clouds(sorted(members))
        self._map = LocalMap(voxel_down(c, self.corner_voxel), voxel_down(s, self.surface_voxel))
        self._members = members
        self._built_version = self._poses_version
        return self._map
