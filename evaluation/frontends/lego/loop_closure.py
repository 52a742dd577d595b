"""ICP loop closure, LeGO-LOAM's option (performLoopClosure; Shan and Englot, IROS 2018, sec.
III-E): the newest keyframe against the keyframes around an old one.

* candidate: the keyframe nearest the newest one within 7 m whose time is more than 30 s away;
* target: that keyframe and its 25 neighbours on each side in the sequence, corners and
  surfaces in the map frame, voxelised at 0.4 m; source: the newest keyframe's corners and
  surfaces in the map frame;
* point-to-point ICP (correspondences up to 100 m, 100 iterations); accepted when the fitness
  (mean squared distance of the correspondences, PCL's score) is below 0.3 m^2;
* the factor: keyframe newest <- candidate, corrected by the ICP's transform, with the fitness as
  the variance of all six components.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import open3d as o3d

from slamgym.evaluation.frontends.lego.keyframes import KeyframeGraph
from slamgym.evaluation.frontends.lego.local_map import voxel_down

SEARCH_RADIUS = 7.0  # m
TIME_GAP = 30.0  # s
NEIGHBOURS = 25  # keyframes on each side
VOXEL = 0.4  # m
MAX_CORRESPONDENCE = 100.0  # m
ITERATIONS = 100
MAX_FITNESS = 0.3  # m^2


@dataclass
class Closure:
    """``newest`` <- ``candidate`` measured as ``T`` (4x4), with ICP's ``fitness`` (m^2)."""

    newest: int
    candidate: int
    T: np.ndarray
    fitness: float


def _cloud(graph: KeyframeGraph, ids) -> np.ndarray:
    out = [np.zeros((0, 3))]
    for k in ids:
        T, f = graph.poses[k], graph.frames[k]
        out.append(np.r_[f.corners, f.surfaces] @ T[:3, :3].T + T[:3, 3])
    return np.concatenate(out)


def candidate(graph: KeyframeGraph, time: float) -> int | None:
    """The old keyframe to close against, or None."""
    if len(graph) < 2:
        return None
    pos = graph.positions
    d = np.linalg.norm(pos[:-1] - pos[-1], axis=1)
    times = np.array([f.time for f in graph.frames[:-1]])
    ok = np.flatnonzero((d <= SEARCH_RADIUS) & (np.abs(times - time) > TIME_GAP))
    return int(ok[np.argmin(d[ok])]) if len(ok) else None


def close(graph: KeyframeGraph, time: float) -> Closure | None:
    """Try to close the newest keyframe (at ``time`` s) with an old one; the closure or None."""
    c = candidate(graph, time)
    if c is None:
        return None
    newest = len(graph) - 1
    lo, hi = max(0, c - NEIGHBOURS), min(newest, c + NEIGHBOURS + 1)
    target = voxel_down(_cloud(graph, range(lo, hi)), VOXEL)
    source = _cloud(graph, [newest])
    if len(target) < 10 or len(source) < 10:
        return None
    pcd = o3d.geometry.PointCloud
    src = pcd(o3d.utility.Vector3dVector(source))
    tgt = pcd(o3d.utility.Vector3dVector(target))
    result = o3d.pipelines.registration.registration_icp(
        src,
        tgt,
        MAX_CORRESPONDENCE,
        np.eye(4),
        o3d.pipelines.registration.TransformationEstimationPointToPoint(),
        o3d.pipelines.registration.ICPConvergenceCriteria(1e-6, 1e-6, ITERATIONS),
    )
    fitness = float(result.inlier_rmse) ** 2
    if not result.correspondence_set or fitness > MAX_FITNESS:
        return None
    corrected = np.asarray(result.transformation) @ graph.poses[newest]  # map <- newest
    T = np.linalg.inv(corrected) @ graph.poses[c]
    return Closure(newest, c, T, fitness)
