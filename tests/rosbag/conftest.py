"""One short recorded run shared by the rosbag tests: the bag, what the env gave at every step,
and the metrics SlamEvaluation computed online in that same run."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest

import slamgym  # noqa: F401  (registers the envs)
from slamgym.agents.record import record_episode
from slamgym.evaluation import SlamEvaluation
from slamgym.evaluation.frontends import make_frontend

LAPS = (
    0.06  # ~18 m of Ramp30: its first turn comes after 10.5 m (a straight line cannot be aligned)
)
FRONTENDS = ("wheel", "kiss-icp")


class StreamLog(gym.Wrapper):
    """Keeps a copy of every (obs, info) the env returned."""

    def __init__(self, env):
        super().__init__(env)
        self.log: list[tuple[dict, dict]] = []

    def reset(self, **kw):
        obs, info = self.env.reset(**kw)
        self.log.append(({k: np.array(v) for k, v in obs.items()}, info))
        return obs, info

    def step(self, action):
        obs, r, term, trunc, info = self.env.step(action)
        self.log.append(({k: np.array(v) for k, v in obs.items()}, info))
        return obs, r, term, trunc, info


@pytest.fixture(scope="session")
def recorded(tmp_path_factory):
    """(bag path, StreamLog of the online run, online info["slam"], the unwrapped env)."""
    out = tmp_path_factory.mktemp("bags") / "ramp30"
    base = gym.make("slamgym/Ramp30-v0", laps=LAPS)
    log = StreamLog(base)
    env = SlamEvaluation(log, {n: make_frontend(n) for n in FRONTENDS}, delta_m=10.0)
    summary = record_episode(env, out, seed=3, metadata={"scenario": "Ramp30"}, progress=False)
    online = {n: dict(r) for n, r in env.results.items()}
    yield out, log.log, online, env.unwrapped, summary
    env.close()


# --- the same recording in the layouts of bags recorded elsewhere ---------------------------
# (tests/rosbag/test_layouts.py). Both are written with rosbags' writers from the messages of
# the `recorded` bag above, so a replay of them can be compared with a replay of that bag.

SEED_IMU_PERIOD_NS = 32_000_000  # the seed's published IMU: ~31 Hz (31.25)
SHORT_LAPS = 0.0066  # ~4 s of Ramp30 (40 scans)


def _own_messages(path):
    """(topic, log ns, message) of a slamgym bag, in log order."""
    from rosbags.rosbag2 import Reader

    from slamgym.rosbag import messages as M

    with Reader(path) as reader:
        for conn, ns, raw in reader.messages():
            yield conn.topic, ns, M.deserialize(raw, conn.msgtype)


def _xyz_cloud(msg, fields, dtype_fields):
    """The points of a slamgym /scan with only ``fields`` (name, numpy format)."""
    from slamgym.rosbag import messages as M

    src = M.cloud_array(msg)
    names = [n for n, _ in dtype_fields]
    dtype = np.dtype(dtype_fields)
    out = np.empty(len(src), dtype)
    for n in names:
        out[n] = src[n]
    return out, dtype, fields


def write_seed_layout(src, dst, gt: str) -> None:
    """ROS 2: /scan PointCloud2 with x y z intensity only (stamp = revolution start), /imu/data
    subsampled to ~31 Hz, /tf_static, no /joint_states; ground truth as /ground_truth/odom and
    the wheel odometry /odom when ``gt == "odom"`` (else neither: the TUM file beside it)."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    from slamgym.rosbag import messages as M

    pf = M.T["sensor_msgs/msg/PointField"]
    fields = [pf(n, 4 * i, pf.FLOAT32, 1) for i, n in enumerate(("x", "y", "z", "intensity"))]
    keep = {M.SCAN, M.IMU, M.TF_STATIC} | ({M.GROUND_TRUTH, M.ODOM} if gt == "odom" else set())
    next_imu = 0
    with Writer(dst, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        conns = {t: w.add_connection(t, M.TOPIC_TYPES[t], typestore=M.TYPESTORE) for t in keep}
        for topic, ns, msg in _own_messages(src):
            if topic not in keep:
                continue
            if topic == M.IMU:
                if M.stamp_ns(msg.header) < next_imu:
                    continue
                next_imu += SEED_IMU_PERIOD_NS
            if topic == M.SCAN:
                pts, dtype, _ = _xyz_cloud(
                    msg, fields, [(n, "<f4") for n in ("x", "y", "z", "intensity")]
                )
                msg = M.T["sensor_msgs/msg/PointCloud2"](
                    header=msg.header,
                    height=1,
                    width=len(pts),
                    fields=fields,
                    is_bigendian=False,
                    point_step=dtype.itemsize,
                    row_step=dtype.itemsize * len(pts),
                    data=pts.view(np.uint8),
                    is_dense=True,
                )
            w.write(conns[topic], ns, M.serialize(msg))


def write_velodyne_ros1(src, dst) -> None:
    """ROS 1 .bag: /velodyne_points (x y z intensity ring time, frame velodyne, stamped at the
    revolution's end with times in (-period, 0] as the ROS 1 driver), /imu/data (200 Hz, frame
    imu_link), /odom, /mocap/pose (geometry_msgs/PoseStamped truth); no /tf_static."""
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_typestore

    from slamgym.rosbag import messages as M

    ts = get_typestore(Stores.ROS1_NOETIC)
    T1 = ts.types
    period_ns = 100_000_000
    pf = T1["sensor_msgs/msg/PointField"]
    layout = [("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("intensity", "<f4")]
    layout += [("ring", "<u2"), ("time", "<f4")]
    offsets = [0, 4, 8, 12, 16, 18]
    codes = [pf.FLOAT32] * 4 + [pf.UINT16, pf.FLOAT32]
    fields = [pf(n, o, c, 1) for (n, _), o, c in zip(layout, offsets, codes)]
    dtype = np.dtype(
        {
            "names": [n for n, _ in layout],
            "formats": [f for _, f in layout],
            "offsets": offsets,
            "itemsize": 22,
        }
    )

    def header(ns, frame):
        return T1["std_msgs/msg/Header"](
            seq=0,
            stamp=T1["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
            frame_id=frame,
        )

    types = {
        "/velodyne_points": "sensor_msgs/msg/PointCloud2",
        "/imu/data": "sensor_msgs/msg/Imu",
        "/odom": "nav_msgs/msg/Odometry",
        "/mocap/pose": "geometry_msgs/msg/PoseStamped",
    }
    with Writer(dst) as w:
        conns = {t: w.add_connection(t, ty, typestore=ts) for t, ty in types.items()}

        def write(topic, ns, msg):
            w.write(conns[topic], ns, ts.serialize_ros1(msg, types[topic]))

        for topic, ns, msg in _own_messages(src):
            if topic == M.SCAN:
                cloud = M.cloud_array(msg)
                pts = np.zeros(len(cloud), dtype)
                for n, _ in layout:
                    pts[n] = cloud[n]
                pts["time"] = cloud["time"] - np.float32(0.1)  # relative to the end stamp
                end = M.stamp_ns(msg.header) + period_ns
                out = T1["sensor_msgs/msg/PointCloud2"](
                    header=header(end, "velodyne"),
                    height=1,
                    width=len(pts),
                    fields=fields,
                    is_bigendian=False,
                    point_step=22,
                    row_step=22 * len(pts),
                    data=pts.view(np.uint8).ravel(),
                    is_dense=True,
                )
                write("/velodyne_points", ns, out)
            elif topic == M.IMU:
                out = T1["sensor_msgs/msg/Imu"](
                    header=header(M.stamp_ns(msg.header), "imu_link"),
                    orientation=T1["geometry_msgs/msg/Quaternion"](
                        x=msg.orientation.x,
                        y=msg.orientation.y,
                        z=msg.orientation.z,
                        w=msg.orientation.w,
                    ),
                    orientation_covariance=msg.orientation_covariance,
                    angular_velocity=T1["geometry_msgs/msg/Vector3"](
                        x=msg.angular_velocity.x, y=msg.angular_velocity.y, z=msg.angular_velocity.z
                    ),
                    angular_velocity_covariance=msg.angular_velocity_covariance,
                    linear_acceleration=T1["geometry_msgs/msg/Vector3"](
                        x=msg.linear_acceleration.x,
                        y=msg.linear_acceleration.y,
                        z=msg.linear_acceleration.z,
                    ),
                    linear_acceleration_covariance=msg.linear_acceleration_covariance,
                )
                write("/imu/data", ns, out)
            elif topic in (M.ODOM, M.GROUND_TRUTH):
                p = msg.pose.pose
                pose = T1["geometry_msgs/msg/Pose"](
                    position=T1["geometry_msgs/msg/Point"](
                        x=p.position.x, y=p.position.y, z=p.position.z
                    ),
                    orientation=T1["geometry_msgs/msg/Quaternion"](
                        x=p.orientation.x, y=p.orientation.y, z=p.orientation.z, w=p.orientation.w
                    ),
                )
                stamp = M.stamp_ns(msg.header)
                if topic == M.GROUND_TRUTH:
                    out = T1["geometry_msgs/msg/PoseStamped"](
                        header=header(stamp, "world"), pose=pose
                    )
                    write("/mocap/pose", ns, out)
                else:
                    zeros = np.zeros(36)
                    tw = T1["geometry_msgs/msg/Twist"](
                        linear=T1["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                        angular=T1["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                    )
                    out = T1["nav_msgs/msg/Odometry"](
                        header=header(stamp, "odom"),
                        child_frame_id="base_link",
                        pose=T1["geometry_msgs/msg/PoseWithCovariance"](
                            pose=pose, covariance=zeros
                        ),
                        twist=T1["geometry_msgs/msg/TwistWithCovariance"](
                            twist=tw, covariance=zeros
                        ),
                    )
                    write("/odom", ns, out)


def write_extrinsics_yaml(extrinsics: dict, path) -> None:
    """The recording's base_link<-lidar and <-imu as the --extrinsics YAML (quaternion x y z w)."""
    from scipy.spatial.transform import Rotation

    lines = []
    for key in ("lidar", "imu"):
        T = np.asarray(extrinsics[key])
        q = Rotation.from_matrix(T[:3, :3]).as_quat()
        lines += [f"{key}:", f"  xyz: {T[:3, 3].tolist()}", f"  quaternion: {q.tolist()}"]
    path.write_text("\n".join(lines) + "\n")


@pytest.fixture(scope="session")
def layouts(tmp_path_factory):
    """A ~4 s run of Ramp30 recorded by `slamgym record` (slamgym's layout, "own") and the
    same run as: seed layout + TUM truth ("seed"), seed layout + odometry truth
    ("seed_odom"), ROS 1 Velodyne layout ("velodyne", with "extrinsics" YAML)."""
    from slamgym.agents.record import record

    d = tmp_path_factory.mktemp("layouts")
    src = d / "own"
    record("Ramp30", src, laps=SHORT_LAPS, seed=3, progress=False)
    out = {"own": src, "seed": d / "seed", "seed_odom": d / "seed_odom"}
    write_seed_layout(src, out["seed"], gt="tum")
    write_seed_layout(src, out["seed_odom"], gt="odom")
    out["gt_tum"] = src / "ground_truth.tum"
    out["velodyne"] = d / "velodyne.bag"
    write_velodyne_ros1(src, out["velodyne"])
    out["extrinsics"] = d / "extrinsics.yaml"
    meta = json.loads((src / "slamgym.json").read_text())
    write_extrinsics_yaml(meta["extrinsics"], out["extrinsics"])
    return out
