"""Hypothesis strategies shared by the property tests: valid trajectories and TUM rows."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy.spatial.transform import Rotation

from slamgym.trajectory import Trajectory

finite = st.floats(allow_nan=False, allow_infinity=False)


@st.composite
def trajectories(draw, min_poses: int = 3, max_poses: int = 40, step_m=(0.05, 2.0)):
    """A random 3D drive: strictly increasing stamps (gaps 1 ms..5 s after a start anywhere in
    +-1e9 s), steps of ``step_m`` metres in random directions, random orientations."""
    n = draw(st.integers(min_poses, max_poses))
    t0 = draw(st.floats(-1e9, 1e9))
    gaps = draw(hnp.arrays(np.float64, n - 1, elements=st.floats(1e-3, 5.0)))
    stamps = t0 + np.concatenate([[0.0], np.cumsum(gaps)])
    dirs = draw(hnp.arrays(np.float64, (n - 1, 3), elements=st.floats(-1.0, 1.0)))
    lengths = draw(hnp.arrays(np.float64, n - 1, elements=st.floats(*step_m)))
    norms = np.linalg.norm(dirs, axis=1, keepdims=True)
    dirs = np.where(norms > 1e-3, dirs / np.maximum(norms, 1e-3), [1.0, 0.0, 0.0])
    start = draw(hnp.arrays(np.float64, 3, elements=st.floats(-1e3, 1e3)))
    xyz = start + np.concatenate([np.zeros((1, 3)), np.cumsum(dirs * lengths[:, None], axis=0)])
    rotvecs = draw(hnp.arrays(np.float64, (n, 3), elements=st.floats(-3.0, 3.0)))
    poses = np.tile(np.eye(4), (n, 1, 1))
    poses[:, :3, :3] = Rotation.from_rotvec(rotvecs).as_matrix()
    poses[:, :3, 3] = xyz
    return Trajectory(stamps, poses)


@st.composite
def rigid_transforms(draw, max_shift: float = 1e3):
    """A 4x4 rotation + translation."""
    T = np.eye(4)
    rotvec = draw(hnp.arrays(np.float64, 3, elements=st.floats(-3.0, 3.0)))
    T[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    T[:3, 3] = draw(hnp.arrays(np.float64, 3, elements=st.floats(-max_shift, max_shift)))
    return T


def tum_text(traj: Trajectory) -> list[list[str]]:
    """The rows of ``traj`` as TUM fields (full precision), one list of 8 strings per pose."""
    rows = np.column_stack((traj.stamps, traj.positions, traj.quat_xyzw))
    return [[repr(float(v)) for v in row] for row in rows]


def join_rows(rows: list[list[str]]) -> str:
    return "".join(" ".join(r) + "\n" for r in rows)
