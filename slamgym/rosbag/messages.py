"""The seed's ROS 2 messages (Table 3.1), built from and parsed back into slamgym's arrays.

Topics, types and frames:

=====================  ==============================  ========  ===============================
topic                  type                            rate      content
=====================  ==============================  ========  ===============================
``/scan``              sensor_msgs/msg/PointCloud2     10 Hz     one revolution, frame ``lidar``
``/camera/compressed`` sensor_msgs/msg/CompressedImage 30 Hz     JPEG, frame ``camera`` (optical)
``/imu/data``          sensor_msgs/msg/Imu             200 Hz    frame ``imu``, with covariances
``/odom``              nav_msgs/msg/Odometry           10 Hz     wheel odometry, odom<-base_link
``/ground_truth/odom`` nav_msgs/msg/Odometry           10 Hz     truth, world<-base_link
``/joint_states``      sensor_msgs/msg/JointState      10 Hz     raw encoder angles (rad)
``/tf``                tf2_msgs/msg/TFMessage          10 Hz     odom->base_link (wheel odometry)
``/tf_static``         tf2_msgs/msg/TFMessage          once      world->odom, base_link->sensors
``/clock``             rosgraph_msgs/msg/Clock         200 Hz    sim time, every physics step
=====================  ==============================  ========  ===============================

``/joint_states`` is not in Table 3.1: ``/odom`` is the integrated pose, from which the encoder
readings cannot be recovered exactly, and a replay must hand front-ends the raw readings.

``/scan`` point layout (little endian, 28 bytes a point, one row, no-returns dropped; ordered
ring by ring, then by column, as ``SlamEnv.lidar_points``): ``x y z`` float32 (m, in the lidar
frame at the point's firing time), ``intensity`` float32 (the seed's 255 (1 - r / max_range)),
``ring`` uint16 (0 = lowest, -15 deg), ``time`` float32 (s since ``header.stamp`` = the start of
the revolution), ``range`` float32 (m). The first six are the Velodyne driver's fields; ``range``
is there because float32 x, y, z cannot give the float32 range back exactly (measured: ~0.4 % of
points have a neighbouring float32 range that rounds to the same x, y, z).
"""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np
from rosbags.typesys import Stores, get_typestore

from slamgym.rosbag.errors import BagError
from slamgym.transforms import mat_to_quat, quat_to_mat

TYPESTORE = get_typestore(Stores.ROS2_HUMBLE)
T = TYPESTORE.types

SCAN = "/scan"
CAMERA = "/camera/compressed"
IMU = "/imu/data"
ODOM = "/odom"
GROUND_TRUTH = "/ground_truth/odom"
JOINT_STATES = "/joint_states"
TF = "/tf"
TF_STATIC = "/tf_static"
CLOCK = "/clock"

TOPIC_TYPES = {
    SCAN: "sensor_msgs/msg/PointCloud2",
    CAMERA: "sensor_msgs/msg/CompressedImage",
    IMU: "sensor_msgs/msg/Imu",
    ODOM: "nav_msgs/msg/Odometry",
    GROUND_TRUTH: "nav_msgs/msg/Odometry",
    JOINT_STATES: "sensor_msgs/msg/JointState",
    TF: "tf2_msgs/msg/TFMessage",
    TF_STATIC: "tf2_msgs/msg/TFMessage",
    CLOCK: "rosgraph_msgs/msg/Clock",
}

WORLD, ODOM_FRAME, BASE_LINK = "world", "odom", "base_link"
SENSOR_FRAMES = {"lidar": "lidar", "imu": "imu", "camera": "camera"}
WHEEL_JOINTS = ("left_wheel_joint", "right_wheel_joint")

_PF = T["sensor_msgs/msg/PointField"]
POINT_DTYPE = np.dtype(
    {
        "names": ["x", "y", "z", "intensity", "ring", "time", "range"],
        "formats": ["<f4", "<f4", "<f4", "<f4", "<u2", "<f4", "<f4"],
        "offsets": [0, 4, 8, 12, 16, 20, 24],
        "itemsize": 28,
    }
)
_PF_CODE = {
    np.dtype("<f4"): _PF.FLOAT32,
    np.dtype("<u2"): _PF.UINT16,
}
_NUMPY_OF_PF = {
    _PF.INT8: "i1",
    _PF.UINT8: "u1",
    _PF.INT16: "i2",
    _PF.UINT16: "u2",
    _PF.INT32: "i4",
    _PF.UINT32: "u4",
    _PF.FLOAT32: "f4",
    _PF.FLOAT64: "f8",
}
POINT_FIELDS = [
    _PF(name, POINT_DTYPE.fields[name][1], _PF_CODE[POINT_DTYPE.fields[name][0]], 1)
    for name in POINT_DTYPE.names
]


# --- time ----------------------------------------------------------------------------------
def to_ns(t: float) -> int:
    """Sim time in seconds -> integer nanoseconds (the bag's clock)."""
    return round(float(t) * 1e9)


def stamp(ns: int):
    return T["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def stamp_ns(header) -> int:
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def _header(ns: int, frame: str):
    return T["std_msgs/msg/Header"](stamp=stamp(ns), frame_id=frame)


def serialize(msg) -> memoryview:
    return TYPESTORE.serialize_cdr(msg, msg.__msgtype__)


def deserialize(data, msgtype: str):
    return TYPESTORE.deserialize_cdr(data, msgtype)


# --- geometry ------------------------------------------------------------------------------
def _vector(v):
    return T["geometry_msgs/msg/Vector3"](x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _quat_wxyz(q):
    return T["geometry_msgs/msg/Quaternion"](
        x=float(q[1]), y=float(q[2]), z=float(q[3]), w=float(q[0])
    )


def _wxyz(q) -> np.ndarray:
    return np.array([q.w, q.x, q.y, q.z])


def pose_to_matrix(position, orientation) -> np.ndarray:
    """4x4 from a geometry_msgs position/translation and orientation/rotation."""
    out = np.eye(4)
    out[:3, :3] = quat_to_mat(_wxyz(orientation))
    out[:3, 3] = position.x, position.y, position.z
    return out


def transform_stamped(ns: int, parent: str, child: str, pose: np.ndarray):
    """geometry_msgs/TransformStamped parent<-child (the transform of child in parent)."""
    return T["geometry_msgs/msg/TransformStamped"](
        header=_header(ns, parent),
        child_frame_id=child,
        transform=T["geometry_msgs/msg/Transform"](
            translation=_vector(pose[:3, 3]), rotation=_quat_wxyz(mat_to_quat(pose[:3, :3]))
        ),
    )


def tf_message(transforms: list):
    return T["tf2_msgs/msg/TFMessage"](transforms=transforms)


def odometry(ns: int, parent: str, child: str, pose: np.ndarray, linear, angular):
    """nav_msgs/Odometry: pose parent<-child; twist (m/s, rad/s) in the child frame (REP 103)."""
    zeros = np.zeros(36)
    return T["nav_msgs/msg/Odometry"](
        header=_header(ns, parent),
        child_frame_id=child,
        pose=T["geometry_msgs/msg/PoseWithCovariance"](
            pose=T["geometry_msgs/msg/Pose"](
                position=T["geometry_msgs/msg/Point"](
                    x=float(pose[0, 3]), y=float(pose[1, 3]), z=float(pose[2, 3])
                ),
                orientation=_quat_wxyz(mat_to_quat(pose[:3, :3])),
            ),
            covariance=zeros,
        ),
        twist=T["geometry_msgs/msg/TwistWithCovariance"](
            twist=T["geometry_msgs/msg/Twist"](linear=_vector(linear), angular=_vector(angular)),
            covariance=zeros,
        ),
    )


def odometry_pose(msg) -> np.ndarray:
    p = msg.pose.pose
    return pose_to_matrix(p.position, p.orientation)


def odometry_twist(msg) -> tuple[np.ndarray, np.ndarray]:
    tw = msg.twist.twist
    return (
        np.array([tw.linear.x, tw.linear.y, tw.linear.z]),
        np.array([tw.angular.x, tw.angular.y, tw.angular.z]),
    )


def clock(ns: int):
    return T["rosgraph_msgs/msg/Clock"](clock=stamp(ns))


# --- encoders ------------------------------------------------------------------------------
def joint_state(ns: int, wheels: np.ndarray):
    """The cumulative left/right encoder angles (rad) as sensor_msgs/JointState positions."""
    return T["sensor_msgs/msg/JointState"](
        header=_header(ns, BASE_LINK),
        name=list(WHEEL_JOINTS),
        position=np.asarray(wheels, dtype=np.float64),
        velocity=np.zeros(0),
        effort=np.zeros(0),
    )


def wheel_angles(msg) -> np.ndarray:
    try:
        index = [list(msg.name).index(j) for j in WHEEL_JOINTS]
    except ValueError:
        raise BagError(
            f"{JOINT_STATES}: joints {list(msg.name)}; expected {list(WHEEL_JOINTS)}"
        ) from None
    return np.asarray(msg.position, dtype=np.float64)[index]


# --- IMU -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class ImuCovariance:
    """Diagonal variances for sensor_msgs/Imu; all zeros is ROS's "covariance unknown"."""

    orientation: float
    angular_velocity: float  # (rad/s)^2
    linear_acceleration: float  # (m/s^2)^2

    @classmethod
    def from_config(cls, config) -> ImuCovariance:
        """Gyro and accelerometer: one sample's white-noise variance (density^2 x rate, as the
        ROS docs suggest for datasheet values). Orientation: 0 = unknown, as the attitude
        filter's error (yaw drifts with the gyro bias) has no fixed variance."""
        return cls(0.0, config.gyro_noise_std**2, config.accel_noise_std**2)

    def __post_init__(self) -> None:
        # the 3x3 row-major arrays the messages carry, built once (200 messages a second)
        for name in ("orientation", "angular_velocity", "linear_acceleration"):
            object.__setattr__(self, f"_{name}", _diag(getattr(self, name)))


def _diag(v: float) -> np.ndarray:
    return np.diag([v, v, v]).ravel().astype(np.float64)


def imu(ns: int, sample: np.ndarray, cov: ImuCovariance):
    """One row of ``obs["imu"]`` (gyro xyz, accel xyz, quat wxyz) as sensor_msgs/Imu."""
    s = np.asarray(sample, dtype=np.float64)
    return T["sensor_msgs/msg/Imu"](
        header=_header(ns, SENSOR_FRAMES["imu"]),
        orientation=_quat_wxyz(s[6:10]),
        orientation_covariance=cov._orientation,
        angular_velocity=_vector(s[0:3]),
        angular_velocity_covariance=cov._angular_velocity,
        linear_acceleration=_vector(s[3:6]),
        linear_acceleration_covariance=cov._linear_acceleration,
    )


def imu_sample(msg) -> np.ndarray:
    """sensor_msgs/Imu -> (10,) float64 gyro xyz, accel xyz, quat wxyz."""
    g, a, q = msg.angular_velocity, msg.linear_acceleration, msg.orientation
    return np.array([g.x, g.y, g.z, a.x, a.y, a.z, q.w, q.x, q.y, q.z])


# --- LiDAR ---------------------------------------------------------------------------------
def point_cloud(ns: int, points, times, rings, ranges, intensity):
    """A revolution as sensor_msgs/PointCloud2 (``POINT_DTYPE`` layout, unorganised, dense)."""
    cloud = np.empty(len(points), POINT_DTYPE)
    cloud["x"], cloud["y"], cloud["z"] = points[:, 0], points[:, 1], points[:, 2]
    cloud["intensity"] = intensity
    cloud["ring"] = rings
    cloud["time"] = times
    cloud["range"] = ranges
    return point_cloud_message(ns, cloud)


def point_cloud_message(ns: int, cloud: np.ndarray):
    """sensor_msgs/PointCloud2 of a ``POINT_DTYPE`` array (stamp = the revolution's start)."""
    n = len(cloud)
    return T["sensor_msgs/msg/PointCloud2"](
        header=_header(ns, SENSOR_FRAMES["lidar"]),
        height=1,
        width=n,
        fields=POINT_FIELDS,
        is_bigendian=False,
        point_step=POINT_DTYPE.itemsize,
        row_step=POINT_DTYPE.itemsize * n,
        data=cloud.view(np.uint8),
        is_dense=True,
    )


def cloud_array(msg) -> np.ndarray:
    """The points of a PointCloud2 as a structured array (any field layout), native order."""
    names, formats, offsets = [], [], []
    endian = ">" if msg.is_bigendian else "<"
    for f in msg.fields:
        if f.datatype not in _NUMPY_OF_PF or f.count != 1:
            continue  # fields slamgym does not read
        names.append(f.name)
        formats.append(endian + _NUMPY_OF_PF[f.datatype])
        offsets.append(f.offset)
    n = int(msg.width) * int(msg.height)
    data = np.asarray(msg.data, dtype=np.uint8)
    if msg.point_step * n > data.size:
        raise BagError(
            f"{SCAN}: {n} points of {msg.point_step} bytes need {msg.point_step * n} bytes, "
            f"the message holds {data.size}"
        )
    dtype = np.dtype(
        {"names": names, "formats": formats, "offsets": offsets, "itemsize": msg.point_step}
    )
    return np.ndarray((n,), dtype, buffer=data.tobytes() if not data.flags.c_contiguous else data)


def range_image(msg, rings: int, columns: int, period: float) -> np.ndarray:
    """Rebuild ``obs["lidar"]`` (rings, columns) float32 from a ``/scan`` message.

    Row = ``ring``; column = ``round(time / period * columns)`` (the column's firing time);
    range = the ``range`` field if present (exact), else the float32 norm of x, y, z. Cells with
    no point stay 0.0 (no return).
    """
    return scan_images(msg, rings, columns, period)[0]


def scan_images(msg, rings: int, columns: int, period: float):
    """:func:`range_image` and the ``intensity`` field in the same cells as uint8 (the
    calibrated reflectivity a realistic recording carries; 0 where no point)."""
    cloud = cloud_array(msg)
    missing = [f for f in ("x", "y", "z", "ring", "time") if f not in (cloud.dtype.names or ())]
    if missing:
        raise BagError(
            f"{SCAN}: PointCloud2 without field(s) {missing} (has {list(cloud.dtype.names)}); "
            "expected x, y, z, ring and time (per-point firing time)"
        )
    ring = cloud["ring"].astype(np.int64)
    with np.errstate(invalid="ignore", over="ignore"):  # garbage is reported below
        col_f = np.rint(cloud["time"].astype(np.float64) * (columns / period))
    if "range" in cloud.dtype.names:
        r = cloud["range"].astype(np.float32)
    else:
        xyz = np.stack([cloud[a].astype(np.float64) for a in "xyz"], -1)
        r = np.linalg.norm(xyz, axis=1).astype(np.float32)
    bad = ~((ring >= 0) & (ring < rings) & (col_f >= 0) & (col_f < columns) & (r > 0))
    bad |= ~np.isfinite(r)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise BagError(
            f"{SCAN}: point {i} has ring {ring[i]}, time {cloud['time'][i]} s, range {r[i]} m; "
            f"expected ring in [0, {rings}), time in [0, {period}) s and a range > 0 "
            "(corrupt data?)"
        )
    col = col_f.astype(np.int64)
    out = np.zeros((rings, columns), np.float32)
    out[ring, col] = r
    intensity = np.zeros((rings, columns), np.uint8)
    if "intensity" in cloud.dtype.names:
        intensity[ring, col] = np.clip(np.rint(cloud["intensity"]), 0, 255)
    return out, intensity


# --- camera --------------------------------------------------------------------------------
def compressed_image(ns: int, image: np.ndarray, quality: int = 90):
    """An RGB frame as a JPEG sensor_msgs/CompressedImage (Pillow's libjpeg encoder)."""
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(image).save(buf, format="JPEG", quality=quality)
    return T["sensor_msgs/msg/CompressedImage"](
        header=_header(ns, SENSOR_FRAMES["camera"]),
        format="rgb8; jpeg compressed bgr8",  # image_transport's name for a JPEG of an rgb8 frame
        data=np.frombuffer(buf.getvalue(), np.uint8),
    )


def decode_image(msg) -> np.ndarray:
    from PIL import Image

    with Image.open(io.BytesIO(np.asarray(msg.data, np.uint8).tobytes())) as im:
        return np.asarray(im.convert("RGB"))
