"""A timestamped SE(3) trajectory, and reading / writing it as TUM or KITTI text files.

TUM rows are ``t x y z qx qy qz qw`` (seconds, metres, unit quaternion, w last); KITTI rows are
the first three rows of the 4x4 pose, row-major, 12 numbers and no timestamp. Poses are
world<-body (the TUM convention).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

SO3_TOL = 1e-6  # same tolerance as evo's lie_algebra.is_so3
KITTI_PROJECT_TOL = 1e-3  # KITTI files print rotations with ~6 digits; project those onto SO(3)


class TrajectoryError(ValueError):
    """A trajectory or trajectory file that cannot be used: too short, unsorted, not SE(3)."""


class Trajectory:
    """N timestamped poses: ``stamps`` (N,) float64 seconds, ``poses`` (N, 4, 4) float64.

    Validated on construction, with the offending index in the message: N >= 2, stamps finite and
    strictly increasing (no duplicates), poses finite with last row ``0 0 0 1`` and an orthonormal,
    right-handed rotation (``|R^T R - I| <= 1e-6``, ``|det R - 1| <= 1e-6``). The arrays are
    read-only copies, so a trajectory never changes after the checks.
    """

    __slots__ = ("stamps", "poses")

    def __init__(self, stamps, poses, *, name: str = "trajectory"):
        try:
            stamps = np.array(stamps, dtype=np.float64)
            poses = np.array(poses, dtype=np.float64)
        except (TypeError, ValueError, OverflowError) as exc:  # ragged, strings, objects
            raise TrajectoryError(
                f"{name}: stamps or poses are not numeric arrays ({exc})"
            ) from None
        _validate(stamps, poses, name)
        stamps.flags.writeable = False
        poses.flags.writeable = False
        self.stamps = stamps
        self.poses = poses

    @classmethod
    def from_xyz_quat(cls, stamps, xyz, quat_xyzw, *, name: str = "trajectory") -> Trajectory:
        """From positions (N, 3) and quaternions (N, 4) in TUM order ``qx qy qz qw``.

        Quaternions are normalised first (files hold ~9 digits), as evo does; a zero one raises.
        """
        xyz = np.asarray(xyz, dtype=np.float64)
        quat = np.asarray(quat_xyzw, dtype=np.float64)
        if xyz.ndim != 2 or xyz.shape[1] != 3 or quat.shape != (len(xyz), 4):
            raise TrajectoryError(
                f"{name}: positions {xyz.shape} and quaternions {quat.shape}; expected (N, 3) "
                "and (N, 4)"
            )
        bad = np.flatnonzero(~np.isfinite(quat).all(axis=1))
        if bad.size:
            raise TrajectoryError(
                f"{name}: quaternion {quat[bad[0]].tolist()} at pose {bad[0]} is not finite; "
                "expected a unit quaternion"
            )
        with np.errstate(over="ignore"):
            norms = np.linalg.norm(quat, axis=1)
        big = np.isinf(norms)  # finite components whose squares overflow: rescale those first
        if big.any():
            quat = quat.copy()
            quat[big] /= np.abs(quat[big]).max(axis=1, keepdims=True)
            norms[big] = np.linalg.norm(quat[big], axis=1)
        bad = np.flatnonzero(~(norms > 1e-12))
        if bad.size:
            raise TrajectoryError(
                f"{name}: quaternion {quat[bad[0]].tolist()} at pose {bad[0]} has norm "
                f"{norms[bad[0]]}; expected a unit quaternion"
            )
        poses = np.tile(np.eye(4), (len(xyz), 1, 1))
        poses[:, :3, :3] = Rotation.from_quat(quat / norms[:, None]).as_matrix()
        poses[:, :3, 3] = xyz
        return cls(stamps, poses, name=name)

    @classmethod
    def _trusted(cls, stamps: np.ndarray, poses: np.ndarray) -> Trajectory:
        """Skip the checks for arrays derived from validated ones (a subset, a rigid motion)."""
        self = object.__new__(cls)
        stamps, poses = np.array(stamps, dtype=np.float64), np.array(poses, dtype=np.float64)
        stamps.flags.writeable = False
        poses.flags.writeable = False
        self.stamps, self.poses = stamps, poses
        return self

    def __len__(self) -> int:
        return len(self.stamps)

    def __repr__(self) -> str:
        return (
            f"Trajectory({len(self)} poses, {self.stamps[0]:.3f}..{self.stamps[-1]:.3f} s, "
            f"{self.path_length:.2f} m)"
        )

    @property
    def positions(self) -> np.ndarray:
        """(N, 3) translations."""
        return self.poses[:, :3, 3]

    @property
    def rotations(self) -> np.ndarray:
        """(N, 3, 3) rotation matrices."""
        return self.poses[:, :3, :3]

    @property
    def quat_xyzw(self) -> np.ndarray:
        """(N, 4) unit quaternions in TUM order, w >= 0."""
        q = Rotation.from_matrix(self.rotations).as_quat()
        return np.where(q[:, 3:] < 0, -q, q)

    @property
    def distances(self) -> np.ndarray:
        """(N,) accumulated path length at each pose, 0 at the first (evo's ``distances``)."""
        return accumulated_distances(self.positions)

    @property
    def path_length(self) -> float:
        return float(self.distances[-1])

    @property
    def duration(self) -> float:
        return float(self.stamps[-1] - self.stamps[0])

    def subset(self, indices, *, stamps=None) -> Trajectory:
        """The poses at ``indices`` (optionally with other stamps), as a new trajectory; the
        stamps must still increase strictly."""
        idx = np.asarray(indices, dtype=np.intp)
        stamps = self.stamps[idx] if stamps is None else np.asarray(stamps, dtype=np.float64)
        ok = stamps.shape == idx.shape and np.isfinite(stamps).all() and (np.diff(stamps) > 0).all()
        if len(idx) < 2 or not ok:
            return Trajectory(stamps, self.poses[idx])  # let the checks name the problem
        return Trajectory._trusted(stamps, self.poses[idx])

    def transformed(self, T: np.ndarray) -> Trajectory:
        """Every pose left-multiplied by the 4x4 ``T`` (a change of world frame)."""
        return Trajectory(self.stamps, T @ self.poses)


def accumulated_distances(positions: np.ndarray) -> np.ndarray:
    """Path length up to each point, the same expression as evo's ``geometry.accumulated_distances``
    (so pair selection sees bit-identical distances)."""
    steps = np.linalg.norm(positions[:-1] - positions[1:], axis=1)
    return np.concatenate((np.array([0.0]), np.cumsum(steps)))


def det3(R: np.ndarray) -> np.ndarray:
    """Determinants of (N, 3, 3) matrices, ``r0 . (r1 x r2)`` (faster than LU for 3x3)."""
    a, b, c = R[:, 0], R[:, 1], R[:, 2]
    return (
        a[:, 0] * (b[:, 1] * c[:, 2] - b[:, 2] * c[:, 1])
        - a[:, 1] * (b[:, 0] * c[:, 2] - b[:, 2] * c[:, 0])
        + a[:, 2] * (b[:, 0] * c[:, 1] - b[:, 1] * c[:, 0])
    )


def _validate(stamps: np.ndarray, poses: np.ndarray, name: str) -> None:
    if stamps.ndim != 1 or poses.ndim != 3 or poses.shape[1:] != (4, 4):
        raise TrajectoryError(
            f"{name}: stamps {stamps.shape} and poses {poses.shape}; expected (N,) and (N, 4, 4)"
        )
    if len(stamps) != len(poses):
        raise TrajectoryError(f"{name}: {len(stamps)} stamps but {len(poses)} poses")
    if len(stamps) < 2:
        raise TrajectoryError(
            f"{name}: {len(stamps)} pose(s); a trajectory needs at least 2 to be evaluated"
        )
    i = np.flatnonzero(~np.isfinite(stamps))
    if i.size:
        raise TrajectoryError(f"{name}: stamp {i[0]} is {stamps[i[0]]}; expected a finite time")
    dt = np.diff(stamps)
    i = np.flatnonzero(dt <= 0)
    if i.size:
        k = i[0]
        what = "duplicate" if dt[k] == 0 else "unsorted"
        raise TrajectoryError(
            f"{name}: {what} stamps at poses {k} and {k + 1} ({float(stamps[k])!r} then "
            f"{float(stamps[k + 1])!r}); expected strictly increasing times"
        )
    i = np.flatnonzero(~np.isfinite(poses).all(axis=(1, 2)))
    if i.size:
        raise TrajectoryError(
            f"{name}: pose {i[0]} holds NaN or inf: {poses[i[0], :3].tolist()}; expected finite"
        )
    i = np.flatnonzero((poses[:, 3] != [0.0, 0.0, 0.0, 1.0]).any(axis=1))
    if i.size:
        raise TrajectoryError(
            f"{name}: pose {i[0]} has last row {poses[i[0], 3].tolist()}; expected [0, 0, 0, 1]"
        )
    R = poses[:, :3, :3]
    ortho = np.abs(R.transpose(0, 2, 1) @ R - np.eye(3)).max(axis=(1, 2))
    det = det3(R)
    bad = (ortho > SO3_TOL) | (np.abs(det - 1.0) > SO3_TOL)
    i = np.flatnonzero(bad)
    if i.size:
        k = i[0]
        raise TrajectoryError(
            f"{name}: rotation of pose {k} is not in SO(3) (|R^T R - I| = {ortho[k]:.2e}, "
            f"det = {det[k]:.6f}); expected orthonormal with det +1 within {SO3_TOL:g}"
        )


# ---------------------------------------------------------------- files


def _read_rows(path: str | os.PathLike, columns: int, fmt: str) -> np.ndarray:
    """Numbers of a whitespace-separated text file, ``#`` comments and blank lines skipped."""
    path = Path(path)
    rows = []
    with path.open(encoding="utf-8", errors="replace") as f:  # a bad byte: "not a number"
        for lineno, line in enumerate(f, start=1):
            text = line.split("#", 1)[0].strip()
            if not text:
                continue
            fields = text.replace(",", " ").split()
            if len(fields) != columns:
                raise TrajectoryError(
                    f"{path}:{lineno}: {len(fields)} values; a {fmt} row has {columns}"
                )
            try:
                rows.append([float(v) for v in fields])
            except ValueError:
                raise TrajectoryError(f"{path}:{lineno}: not a number in {text!r}") from None
    if not rows:
        raise TrajectoryError(f"{path}: no poses (empty file); expected {fmt} rows")
    return np.array(rows, dtype=np.float64)


def read_tum(path: str | os.PathLike) -> Trajectory:
    """Read a TUM file, ``t x y z qx qy qz qw`` per row (evo's ``read_tum_trajectory_file``)."""
    m = _read_rows(path, 8, "TUM (t x y z qx qy qz qw)")
    return Trajectory.from_xyz_quat(m[:, 0], m[:, 1:4], m[:, 4:8], name=str(path))


def write_tum(traj: Trajectory, path: str | os.PathLike) -> None:
    """Write ``traj`` as TUM; stamps to the nanosecond, poses to full double precision."""
    rows = np.column_stack((traj.stamps, traj.positions, traj.quat_xyzw))
    _atomic_savetxt(path, rows, ["%.9f"] + ["%.17g"] * 7)


def read_kitti(path: str | os.PathLike, stamps=None) -> Trajectory:
    """Read a KITTI pose file (12 numbers per row: ``r11 r12 r13 tx r21 ... r33 tz``).

    KITTI carries no time: ``stamps`` is an array of N times, a path to a file with one time per
    row (KITTI odometry's ``times.txt``), or None for the frame index (0, 1, 2, ... s). Rotations
    printed with few digits are projected onto SO(3) (nearest rotation, via SVD); rows further
    than 1e-3 from orthonormal raise.
    """
    m = _read_rows(path, 12, "KITTI (3x4 pose)")
    poses = np.tile(np.eye(4), (len(m), 1, 1))
    poses[:, :3, :] = m.reshape(-1, 3, 4)
    R = poses[:, :3, :3]
    err = np.abs(R.transpose(0, 2, 1) @ R - np.eye(3)).max(axis=(1, 2))
    bad = np.flatnonzero(~(err <= KITTI_PROJECT_TOL))
    if bad.size:
        raise TrajectoryError(
            f"{path}: rotation of row {bad[0] + 1} is {err[bad[0]]:.2e} from orthonormal; "
            f"expected within {KITTI_PROJECT_TOL:g}"
        )
    u, _, vt = np.linalg.svd(R)
    fix = np.ones((len(m), 3))
    fix[:, 2] = np.sign(np.linalg.det(u @ vt))  # keep det +1
    poses[:, :3, :3] = (u * fix[:, None, :]) @ vt
    if stamps is None:
        stamps = np.arange(len(m), dtype=np.float64)
    elif isinstance(stamps, (str, os.PathLike)):
        stamps = _read_rows(stamps, 1, "time (one number)")[:, 0]
    return Trajectory(stamps, poses, name=str(path))


def write_kitti(traj: Trajectory, path: str | os.PathLike) -> None:
    """Write ``traj`` as KITTI (poses only: KITTI has no stamps; keep them in a TUM file)."""
    _atomic_savetxt(path, traj.poses[:, :3, :].reshape(-1, 12), "%.17g")


def _atomic_savetxt(path: str | os.PathLike, rows: np.ndarray, fmt) -> None:
    # A temp file in the same directory, then rename: readers never see half a file.
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        np.savetxt(tmp, rows, fmt=fmt, delimiter=" ")
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
