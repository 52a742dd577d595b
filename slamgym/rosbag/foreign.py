"""Read a ROS 1 (``.bag``) or ROS 2 bag recorded elsewhere as per-revolution steps.

:class:`ForeignBagReader` opens the bag with rosbags' ``AnyReader`` (ROS 1 messages decode from
the definitions stored in the bag, ROS 2 ones from theirs or ROS 2 Humble's), finds each role's
topic (:class:`~slamgym.rosbag.layout.BagLayout`), reads the small streams whole (IMU, wheel
odometry, ground truth, ``/tf_static``) and streams the clouds one revolution at a time.

A step is one cloud (:mod:`slamgym.rosbag.clouds`): its revolution spans ``[start, start +
period)``; the IMU samples stamped in that interval (any rate: K varies from scan to scan), the
odometry and the ground truth interpolated at its end. Clouds whose interval the ground truth
(or the odometry) does not cover are skipped (``skipped`` counts them), so a mocap recording that
starts late or stops early still replays.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader

from slamgym.rosbag import messages as M
from slamgym.rosbag.clouds import Revolution, revolution
from slamgym.rosbag.errors import (
    BagError,
    ExtrinsicsError,
    GroundTruthError,
    MissingTopicError,
    UnsupportedMessageError,
)
from slamgym.rosbag.extrinsics import chain, read_extrinsics_yaml, tf_tree
from slamgym.rosbag.layout import BagLayout
from slamgym.rosbag.poses import POSE_TYPES, PoseTrack, message_pose
from slamgym.rosbag.reader import checked_messages

CLOUD = "sensor_msgs/msg/PointCloud2"
IMU = "sensor_msgs/msg/Imu"
ODOMETRY = "nav_msgs/msg/Odometry"
TF = "tf2_msgs/msg/TFMessage"


@dataclass
class ForeignStep:
    """The start (``scan is None``) or one revolution: ``end_ns`` its end, ``imu`` (K, 10)
    float64 rows (gyro, accel, quaternion wxyz) stamped ``imu_ns``, ``odom`` odom<-base_link
    (None without an odometry topic), ``gt_pose`` world<-base_link and its world-frame twist."""

    end_ns: int
    scan: Revolution | None
    imu: np.ndarray
    imu_ns: np.ndarray
    odom: np.ndarray | None
    gt_pose: np.ndarray
    gt_twist: tuple[np.ndarray, np.ndarray]


class ForeignBagReader:
    """An open bag read with ``layout``. ``topics``: name -> (type, count); ``lidar_topic``,
    ``imu_topic`` (or None), ``odom_topic`` (or None); ``extrinsics`` base_link<-sensor;
    ``extrinsics_source`` says where they came from; ``n_clouds`` the clouds in the bag."""

    def __init__(self, path: str | os.PathLike, layout: BagLayout) -> None:
        path = Path(path)
        self.path, self.layout, self.config = path, layout, layout.lidar
        if not path.exists():
            raise BagError(f"{path}: no such bag")
        if path.is_dir() and not (path / "metadata.yaml").exists():
            raise BagError(
                f"{path} has no metadata.yaml: not a complete rosbag2 bag (its recording was "
                "interrupted, or this is not a bag folder)"
            )
        try:
            self.reader = AnyReader([path], default_typestore=M.TYPESTORE)
            self.reader.open()
        except Exception as exc:  # rosbags' reader errors, OSError, struct errors
            raise BagError(f"{path}: cannot open the bag (truncated or corrupt?): {exc}") from exc
        self.topics = {t: (i.msgtype, i.msgcount) for t, i in self.reader.topics.items()}
        self.lidar_topic = self._role("LiDAR", layout.lidar_topic, (CLOUD,), "--lidar-topic")
        self.imu_topic = self._role("IMU", layout.imu_topic, (IMU,), "--imu-topic", required=False)
        self.odom_topic = None
        if layout.odom_topic is not None:
            self.odom_topic = self._role("odometry", layout.odom_topic, (ODOMETRY,), "")
        self.n_clouds = self.topics[self.lidar_topic][1]
        if self.n_clouds == 0:
            raise BagError(f"{path}: {self.lidar_topic} has no messages")
        self.gt = self._ground_truth()
        self.odom = None
        if self.odom_topic is not None:
            self.odom = self._track(self.odom_topic, f"{path}: {self.odom_topic}")
        self.imu_ns, self.imu = self._imu()
        self.extrinsics, self.extrinsics_source = self._extrinsics()
        self.skipped = 0

    # --- topics ------------------------------------------------------------------------------
    def _listing(self) -> str:
        return ", ".join(f"{t} ({ty}, {n} msgs)" for t, (ty, n) in sorted(self.topics.items()))

    def _role(self, role, topic, types, option, required=True) -> str | None:
        if topic is not None:
            if topic not in self.topics:
                raise MissingTopicError(
                    f"{self.path}: no {role} topic {topic}; the bag has: {self._listing()}"
                )
            if self.topics[topic][0] not in types:
                raise UnsupportedMessageError(
                    f"{self.path}: {topic} has type {self.topics[topic][0]}; the {role} must be "
                    f"{' or '.join(types)}"
                )
            return topic
        found = sorted(t for t, (ty, _) in self.topics.items() if ty in types)
        if len(found) == 1:
            return found[0]
        if not found and not required:
            return None
        what = "no" if not found else f"{len(found)} ({', '.join(found)})"
        raise MissingTopicError(
            f"{self.path}: {what} {' or '.join(types)} topics for the {role}; name it with "
            f"{option}. The bag has: {self._listing()}"
        )

    def _messages(self, topics) -> Iterator[tuple[str, str, int, object]]:
        """(topic, type, log ns, message) in log-time order; errors name the message."""
        conns = [c for c in self.reader.connections if c.topic in topics]
        for conn, ns, msg in checked_messages(
            self.path, self.reader, conns, self.reader.deserialize
        ):
            yield conn.topic, conn.msgtype, ns, msg

    def _first(self, topic: str):
        for _, _, _, msg in self._messages([topic]):
            return msg
        raise BagError(f"{self.path}: {topic} has no messages")

    # --- the small streams -------------------------------------------------------------------
    def _track(self, topic: str, name: str) -> PoseTrack:
        ns, poses = [], []
        for _, msgtype, _, msg in self._messages([topic]):
            ns.append(M.stamp_ns(msg.header))
            poses.append(message_pose(msg, msgtype))
        return PoseTrack(ns, poses, name)

    def _ground_truth(self) -> PoseTrack:
        lay = self.layout
        if lay.gt_file is not None:
            return PoseTrack.from_tum(lay.gt_file)
        if lay.gt_topic is None:
            raise GroundTruthError(
                f"{self.path}: no ground truth given; pass --gt-topic TOPIC (one of "
                f"{', '.join(t.rsplit('/', 1)[-1] for t in POSE_TYPES)}) or --gt FILE.tum. The "
                f"bag has: {self._listing()}"
            )
        self._role("ground-truth", lay.gt_topic, POSE_TYPES, "--gt-topic")
        return self._track(lay.gt_topic, f"{self.path}: {lay.gt_topic}")

    def _imu(self) -> tuple[np.ndarray, np.ndarray]:
        if self.imu_topic is None:
            return np.zeros(0, np.int64), np.zeros((0, 10))
        ns, rows = [], []
        for _, _, _, msg in self._messages([self.imu_topic]):
            ns.append(M.stamp_ns(msg.header))
            rows.append(M.imu_sample(msg))
        ns = np.asarray(ns, dtype=np.int64)
        rows = np.asarray(rows, dtype=np.float64).reshape(-1, 10)
        order = np.argsort(ns, kind="stable")
        return ns[order], rows[order]

    def _extrinsics(self) -> tuple[dict[str, np.ndarray], str]:
        frames = {"lidar": self._first(self.lidar_topic).header.frame_id}
        if self.imu_topic is not None:
            frames["imu"] = self._first(self.imu_topic).header.frame_id
        if self.layout.extrinsics_file is not None:
            given = read_extrinsics_yaml(self.layout.extrinsics_file)
            lacking = [k for k in frames if k not in given]
            if lacking:
                raise ExtrinsicsError(
                    f"{self.layout.extrinsics_file}: no {' or '.join(lacking)} entry; the bag "
                    f"has {', '.join(frames)} data"
                )
            return {k: given[k] for k in frames}, str(self.layout.extrinsics_file)
        statics = [t for t, (ty, _) in self.topics.items() if t.endswith("tf_static") and ty == TF]
        tree = tf_tree(msg for _, _, _, msg in self._messages(statics)) if statics else {}
        base = self.layout.base_frame
        out = {k: chain(tree, base, frame) for k, frame in frames.items()}
        lacking = [f"{base} -> {frames[k]} ({k})" for k, T in out.items() if T is None]
        if lacking:
            where = (
                f"/tf_static has {sorted(f'{p} -> {c}' for c, (p, _) in tree.items())}"
                if tree
                else "the bag has no /tf_static"
            )
            raise ExtrinsicsError(
                f"{self.path}: no transform {', '.join(lacking)}: {where}. Pass --extrinsics "
                "FILE.yaml (lidar: and imu: with xyz and quaternion or rpy; docs/usage.md) or "
                "--base-frame"
            )
        return out, "/tf_static"

    # --- the stream --------------------------------------------------------------------------
    def _covered(self, a: int, b: int) -> bool:
        tracks = [self.gt] + ([self.odom] if self.odom is not None else [])
        return all(t.covers(a) and t.covers(b) for t in tracks)

    def _state(self, end_ns: int, scan, lo: int, hi: int) -> ForeignStep:
        i, j = np.searchsorted(self.imu_ns, [lo, hi])  # samples in [lo, hi)
        lin, ang = self.gt.twist(end_ns)
        return ForeignStep(
            end_ns=end_ns,
            scan=scan,
            imu=self.imu[i:j],
            imu_ns=self.imu_ns[i:j],
            odom=None if self.odom is None else self.odom.at(end_ns),
            gt_pose=self.gt.at(end_ns),
            gt_twist=(lin, ang),
        )

    def steps(self) -> Iterator[ForeignStep]:
        """The start (the first played cloud's start, ``imu`` its last sample before), then one
        :class:`ForeignStep` a cloud, streamed."""
        period = M.to_ns(self.config.period)
        started, last_end = False, None
        self.skipped = 0
        for _, _, _, msg in self._messages([self.lidar_topic]):
            try:
                scan = revolution(msg, self.config, self.layout.scan_stamp, self.lidar_topic)
            except BagError as exc:
                raise BagError(f"{self.path}: {exc}") from exc
            start, end = scan.start_ns, scan.start_ns + period
            if not self._covered(start, end):
                self.skipped += 1
                continue
            if not started:
                started = True
                before = max(int(np.searchsorted(self.imu_ns, start)) - 1, 0)
                yield self._state(start, None, before, before + 1)
            elif end <= last_end:
                raise BagError(
                    f"{self.path}: {self.lidar_topic}: a revolution ending at {end} ns after one "
                    f"ending at {last_end} ns; expected the clouds in time order"
                )
            yield self._state(end, scan, start, end)
            last_end = end
        if not started:
            g0, g1 = self.gt.span_ns
            raise GroundTruthError(
                f"{self.path}: none of the {self.n_clouds} clouds of {self.lidar_topic} lies in "
                f"the ground truth's time span {g0 * 1e-9:.3f}..{g1 * 1e-9:.3f} s"
                + (" (and the odometry's)" if self.odom is not None else "")
                + "; are they on the same clock?"
            )

    def close(self) -> None:
        self.reader.close()
