"""Pose streams of a recording (ground truth, wheel odometry), looked up at the scans' times.

:class:`PoseTrack` holds stamped poses (integer ns, strictly increasing) and gives the pose at
any time inside their span: the stored pose itself at an exact stamp, else the geodesic
interpolation between its neighbours (position linearly, rotation along the shortest arc).
Sources: a TUM file, or a topic of nav_msgs/Odometry, geometry_msgs/PoseStamped,
PoseWithCovarianceStamped or TransformStamped (the motion-capture drivers' types), each stamped
by its header.
"""

from __future__ import annotations

import os

import numpy as np
from scipy.spatial.transform import Rotation

from slamgym.rosbag import messages as M
from slamgym.rosbag.errors import BagError, GroundTruthError
from slamgym.trajectory import TrajectoryError, read_tum
from slamgym.transforms import interpolate_poses

POSE_TYPES = (
    "nav_msgs/msg/Odometry",
    "geometry_msgs/msg/PoseStamped",
    "geometry_msgs/msg/PoseWithCovarianceStamped",
    "geometry_msgs/msg/TransformStamped",
)


def message_pose(msg, msgtype: str) -> np.ndarray:
    """parent<-child 4x4 of one message of a :data:`POSE_TYPES` type."""
    if msgtype == "nav_msgs/msg/Odometry" or msgtype.endswith("PoseWithCovarianceStamped"):
        p = msg.pose.pose
    elif msgtype == "geometry_msgs/msg/PoseStamped":
        p = msg.pose
    elif msgtype == "geometry_msgs/msg/TransformStamped":
        t = msg.transform
        return M.pose_to_matrix(t.translation, t.rotation)
    else:
        raise BagError(f"{msgtype} is not a pose type; expected one of {', '.join(POSE_TYPES)}")
    return M.pose_to_matrix(p.position, p.orientation)


class PoseTrack:
    """Stamped poses ``ns`` (N,) int64, ``poses`` (N, 4, 4); ``name`` says where they are from."""

    def __init__(self, ns, poses, name: str) -> None:
        ns = np.asarray(ns, dtype=np.int64)
        poses = np.asarray(poses, dtype=np.float64).reshape(-1, 4, 4)
        if len(ns) == 0:
            raise GroundTruthError(f"{name}: no poses")
        if len(ns) != len(poses):
            raise GroundTruthError(f"{name}: {len(ns)} stamps for {len(poses)} poses")
        order = np.argsort(ns, kind="stable")  # bags log in arrival order, not stamp order
        ns, poses = ns[order], poses[order]
        dup = np.flatnonzero(np.diff(ns) == 0)
        if dup.size:
            raise GroundTruthError(
                f"{name}: two poses stamped {ns[dup[0]]} ns; expected distinct stamps"
            )
        self.ns, self.poses, self.name = ns, poses, name

    @classmethod
    def from_tum(cls, path: str | os.PathLike) -> PoseTrack:
        try:
            traj = read_tum(path)
        except (OSError, TrajectoryError) as exc:
            raise GroundTruthError(f"{path}: cannot read the TUM ground truth: {exc}") from exc
        return cls(np.rint(traj.stamps * 1e9).astype(np.int64), traj.poses, str(path))

    @property
    def span_ns(self) -> tuple[int, int]:
        return int(self.ns[0]), int(self.ns[-1])

    def covers(self, ns: int) -> bool:
        return self.ns[0] <= ns <= self.ns[-1]

    def at(self, ns: int) -> np.ndarray:
        """The pose at ``ns`` (inside the span; exact at a stored stamp)."""
        if not self.covers(ns):
            raise GroundTruthError(
                f"{self.name}: no pose at {ns} ns; its poses span {self.ns[0]}..{self.ns[-1]} ns"
            )
        i = int(np.searchsorted(self.ns, ns))
        if self.ns[i] == ns:
            return self.poses[i].copy()
        f = (ns - self.ns[i - 1]) / (self.ns[i] - self.ns[i - 1])
        R, p = interpolate_poses(self.poses[i - 1 : i], self.poses[i : i + 1], [0], [f])
        out = np.eye(4)
        out[:3, :3], out[:3, 3] = R[0], p[0]
        return out

    def twist(self, ns: int) -> tuple[np.ndarray, np.ndarray]:
        """(linear, angular) velocity in the world frame at ``ns``, by central differences of
        the neighbouring stored poses (zeros with a single pose)."""
        if len(self.ns) < 2:
            return np.zeros(3), np.zeros(3)
        i = int(np.clip(np.searchsorted(self.ns, ns), 1, len(self.ns) - 1))
        a, b = self.poses[i - 1], self.poses[i]
        dt = (self.ns[i] - self.ns[i - 1]) * 1e-9
        w = Rotation.from_matrix(b[:3, :3] @ a[:3, :3].T).as_rotvec() / dt
        return (b[:3, 3] - a[:3, 3]) / dt, w
