"""A recording's sensor extrinsics (base_link<-sensor, 4x4): from ``/tf_static``, or from YAML.

``/tf_static``: the transforms of every message, chained from the sensor's frame (its
messages' ``header.frame_id``) up to the base frame, so ``base_link -> velodyne_base ->
velodyne`` works as well as a direct ``base_link -> velodyne``.

The YAML (``slamgym replay --extrinsics FILE.yaml``) gives each sensor's pose in base_link,
position in metres and orientation as a quaternion (``x y z w``, ROS order) or roll, pitch,
yaw (radians, or degrees under ``rpy_deg``; applied as R = Rz(yaw) Ry(pitch) Rx(roll), as
ROS's ``tf2::Quaternion::setRPY``)::

    lidar:
      xyz: [0.0, 0.0, 0.8]
      rpy_deg: [0.0, 0.0, 0.0]
    imu:
      xyz: [0.1, 0.0, 0.3]
      quaternion: [0.0, 0.0, 0.0, 1.0]
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from slamgym.rosbag import messages as M
from slamgym.rosbag.errors import ExtrinsicsError

SENSORS = ("lidar", "imu")
_ORIENTATION_KEYS = ("quaternion", "rpy", "rpy_deg")


def tf_tree(tf_messages) -> dict[str, tuple[str, np.ndarray]]:
    """child frame -> (parent frame, parent<-child 4x4) of TFMessages (the last one wins)."""
    tree = {}
    for msg in tf_messages:
        for tr in msg.transforms:
            t = tr.transform
            tree[tr.child_frame_id.lstrip("/")] = (
                tr.header.frame_id.lstrip("/"),
                M.pose_to_matrix(t.translation, t.rotation),
            )
    return tree


def chain(tree: dict[str, tuple[str, np.ndarray]], base: str, frame: str) -> np.ndarray | None:
    """base<-frame through ``tree``, or None when ``frame`` does not hang below ``base``."""
    base, frame = base.lstrip("/"), frame.lstrip("/")
    out, seen = np.eye(4), set()
    while frame != base:
        if frame not in tree or frame in seen:
            return None
        seen.add(frame)
        parent, T = tree[frame]
        out = T @ out
        frame = parent
    return out


def _vector(entry: dict, key: str, n: int, where: str) -> np.ndarray:
    value = entry[key]
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        v = np.zeros(0)
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise ExtrinsicsError(f"{where}.{key} = {value!r}; expected {n} finite numbers")
    return v


def pose_from_entry(entry, where: str) -> np.ndarray:
    """base_link<-sensor from one YAML entry (``xyz`` and one of quaternion / rpy / rpy_deg)."""
    if not isinstance(entry, dict) or "xyz" not in entry:
        raise ExtrinsicsError(f"{where}: expected a mapping with 'xyz' and an orientation")
    given = [k for k in _ORIENTATION_KEYS if k in entry]
    if len(given) != 1:
        raise ExtrinsicsError(
            f"{where}: give exactly one orientation of {', '.join(_ORIENTATION_KEYS)}, got "
            f"{given or 'none'}"
        )
    unknown = set(entry) - {"xyz", *_ORIENTATION_KEYS}
    if unknown:
        raise ExtrinsicsError(f"{where}: unknown key(s) {sorted(unknown)}")
    out = np.eye(4)
    out[:3, 3] = _vector(entry, "xyz", 3, where)
    key = given[0]
    if key == "quaternion":
        q = _vector(entry, key, 4, where)
        if not math.isclose(np.linalg.norm(q), 1.0, abs_tol=1e-3):
            raise ExtrinsicsError(f"{where}.quaternion {q.tolist()} is not unit length (x y z w)")
        out[:3, :3] = Rotation.from_quat(q).as_matrix()
    else:
        rpy = _vector(entry, key, 3, where)
        out[:3, :3] = Rotation.from_euler("xyz", rpy, degrees=key == "rpy_deg").as_matrix()
    return out


def read_extrinsics_yaml(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """sensor name (``lidar``, ``imu``) -> base_link<-sensor from the YAML file at ``path``."""
    from ruamel.yaml import YAML, YAMLError

    path = Path(path)
    try:
        data = YAML(typ="safe").load(path.read_text())
    except OSError as exc:
        raise ExtrinsicsError(f"{path}: cannot read the extrinsics file: {exc}") from exc
    except YAMLError as exc:
        raise ExtrinsicsError(f"{path}: not valid YAML: {exc}") from exc
    if not isinstance(data, dict) or not data:
        raise ExtrinsicsError(f"{path}: expected a mapping with keys {', '.join(SENSORS)}")
    unknown = set(data) - set(SENSORS)
    if unknown:
        raise ExtrinsicsError(
            f"{path}: unknown sensor(s) {sorted(unknown)}; expected {', '.join(SENSORS)}"
        )
    return {name: pose_from_entry(entry, f"{path}: {name}") for name, entry in data.items()}
