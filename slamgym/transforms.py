"""Small SE(3) helpers on 4x4 matrices and MuJoCo's wxyz quaternions, and the pose
interpolation the spinning LiDAR casts its columns from."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion (w, x, y, z); works on (..., 4)."""
    q = np.asarray(q, dtype=float)
    if q.shape == (4,):
        # one pose per physics substep: scalar math, the same arithmetic without numpy's
        # per-call overhead
        w, x, y, z = q.tolist()
        return np.array(
            (
                (1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
                (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
                (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)),
            )
        )
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def mat_to_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix, w >= 0 (Shepperd's method)."""
    R = np.asarray(R, dtype=float)
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif R[1, 1] > R[2, 2]:
        s = 2.0 * np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def pose(R: np.ndarray, t: np.ndarray) -> np.ndarray:
    """4x4 homogeneous transform from a rotation and a translation."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = t
    return T


def pose_from_qpos(qpos7: np.ndarray) -> np.ndarray:
    """world<-body pose of a free joint's qpos (x, y, z, qw, qx, qy, qz)."""
    return pose(quat_to_mat(qpos7[3:7]), qpos7[:3])


def yaw_quat(yaw: float) -> np.ndarray:
    return np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])


def rpy_from_mat(R: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw (ZYX convention) in radians."""
    pitch = float(np.arcsin(np.clip(-R[2, 0], -1.0, 1.0)))
    roll = float(np.arctan2(R[2, 1], R[2, 2]))
    yaw = float(np.arctan2(R[1, 0], R[0, 0]))
    return roll, pitch, yaw


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def _skew(v: np.ndarray) -> np.ndarray:
    K = np.zeros(v.shape[:-1] + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return K


class PoseSegments:
    """Pose segments T_a[i] -> T_b[i]: geodesic rotation, linear position, evaluated in bulk.

    The relative rotation R_a^T R_b = Exp(angle * axis); at fraction f the rotation is
    R_a Exp(f angle axis) = R_a + sin(f angle) R_a K + (1 - cos(f angle)) R_a K^2 (Rodrigues,
    K = [axis]x), exact, and the position p_a + f (p_b - p_a). So R(f) X and p(f) for fixed X
    are one small contraction of per-sample coefficients (1, sin, 1 - cos, f) with a
    per-segment table.
    """

    def __init__(self, T_a: np.ndarray, T_b: np.ndarray) -> None:
        Ra, Rb = T_a[:, :3, :3], T_b[:, :3, :3]
        M = np.swapaxes(Ra, 1, 2) @ Rb
        s = np.stack(
            [M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0], M[:, 1, 0] - M[:, 0, 1]], -1
        )
        sn = np.linalg.norm(s, axis=-1)  # 2 sin(angle)
        angle = np.arctan2(sn, M[:, 0, 0] + M[:, 1, 1] + M[:, 2, 2] - 1.0)
        axis = np.where(sn[:, None] > 0, s / np.where(sn > 0, sn, 1.0)[:, None], [0.0, 0.0, 1.0])
        near_pi = angle > np.pi - 1e-6  # the skew part loses the axis there
        if near_pi.any():
            rv = Rotation.from_matrix(M[near_pi]).as_rotvec()
            angle[near_pi] = np.linalg.norm(rv, axis=-1)
            axis[near_pi] = rv / angle[near_pi, None]
        self.angle = angle
        K = _skew(axis)
        P = Ra @ K
        self._mats = np.stack([Ra, P, P @ K], axis=1)  # (S, 3, 3, 3): R_a, R_a K, R_a K^2
        self._pa = T_a[:, :3, 3]
        self._dp = T_b[:, :3, 3] - T_a[:, :3, 3]

    def evaluate(
        self,
        index: np.ndarray,
        fraction: np.ndarray,
        X: np.ndarray,
        per_segment: int | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(R X (N,3,m), p (N,3)) at the samples; X (3, m) fixed.

        ``per_segment = n`` says the samples are sorted by segment, n per segment (fast path).
        """
        S, m = len(self.angle), X.shape[1]
        phi = fraction * self.angle[index]
        coef = np.empty((len(phi), 4))
        coef[:, 0] = 1.0
        np.sin(phi, out=coef[:, 1])
        half = np.sin(0.5 * phi)
        np.multiply(2.0 * half, half, out=coef[:, 2])
        coef[:, 3] = fraction
        table = np.zeros((S, 4, 3 * m + 3))
        table[:, :3, : 3 * m] = (self._mats @ X).reshape(S, 3, 3 * m)
        table[:, 0, 3 * m :] = self._pa
        table[:, 3, 3 * m :] = self._dp
        if per_segment is not None:
            out = (coef.reshape(S, per_segment, 4) @ table).reshape(len(phi), -1)
        else:
            out = np.einsum("nj,njm->nm", coef, table[index])
        return out[:, : 3 * m].reshape(-1, 3, m), out[:, 3 * m :]


def interpolate_poses(
    T_a: np.ndarray, T_b: np.ndarray, index: np.ndarray, fraction: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Poses between ``T_a[index]`` and ``T_b[index]`` (K,4,4) at ``fraction`` (N,) in [0, 1].

    Position linearly, rotation along the geodesic (R_a Exp(f Log(R_a^T R_b)), i.e. slerp).
    Returns rotations (N,3,3) and positions (N,3).
    """
    seg = PoseSegments(np.asarray(T_a, dtype=np.float64), np.asarray(T_b, dtype=np.float64))
    index, fraction = np.asarray(index), np.asarray(fraction, dtype=np.float64)
    return seg.evaluate(index, fraction, np.eye(3))
