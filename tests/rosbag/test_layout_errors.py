"""Bags from elsewhere that cannot be replayed as asked: a typed BagError naming the problem."""

from __future__ import annotations

import numpy as np
import pytest

from slamgym.envs.replay_env import BagReplayEnv
from slamgym.frontend import FrontendSpec, imu_sample_period
from slamgym.rosbag.errors import (
    ExtrinsicsError,
    GroundTruthError,
    MissingTopicError,
    UnsupportedMessageError,
)
from slamgym.rosbag.extrinsics import read_extrinsics_yaml
from slamgym.rosbag.layout import BagLayout


def test_missing_topic_lists_the_bags_topics(layouts):
    with pytest.raises(MissingTopicError, match="no LiDAR topic /points") as err:
        BagReplayEnv(layouts["velodyne"], BagLayout(lidar_topic="/points", gt_topic="/mocap/pose"))
    for topic in ("/velodyne_points (sensor_msgs/msg/PointCloud2", "/imu/data", "/mocap/pose"):
        assert topic in str(err.value)


def test_unsupported_message_type(layouts):
    with pytest.raises(UnsupportedMessageError, match="/imu/data has type sensor_msgs/msg/Imu"):
        BagReplayEnv(layouts["velodyne"], BagLayout(lidar_topic="/imu/data"))
    with pytest.raises(UnsupportedMessageError, match="ground-truth must be nav_msgs/msg/Odom"):
        BagReplayEnv(layouts["velodyne"], BagLayout(gt_topic="/imu/data"))


def test_no_ground_truth(layouts):
    with pytest.raises(GroundTruthError, match="pass --gt-topic TOPIC .* or --gt FILE.tum"):
        BagReplayEnv(layouts["seed"], BagLayout())


def test_ground_truth_on_another_clock(layouts, tmp_path):
    tum = tmp_path / "late.tum"
    rows = np.loadtxt(layouts["gt_tum"])
    rows[:, 0] += 1000.0  # no overlap with the scans
    np.savetxt(tum, rows)
    env = BagReplayEnv(layouts["seed"], BagLayout(gt_file=tum))
    with pytest.raises(GroundTruthError, match="none of the .* clouds .* same clock"):
        env.reset()


def test_no_extrinsics(layouts):
    with pytest.raises(ExtrinsicsError, match=r"base_link -> velodyne \(lidar\).*no /tf_static"):
        BagReplayEnv(layouts["velodyne"], BagLayout(gt_topic="/mocap/pose"))


@pytest.mark.parametrize(
    "text, match",
    [
        ("lidar: [1, 2]", "expected a mapping with 'xyz'"),
        ("lidar: {xyz: [0, 0, 1]}", "exactly one orientation"),
        ("lidar: {xyz: [0, 0], rpy: [0, 0, 0]}", r"xyz = \[0, 0\]; expected 3 finite"),
        ("lidar: {xyz: [0, 0, 1], quaternion: [0, 0, 0, 2]}", "not unit length"),
        ("camera: {xyz: [0, 0, 1], rpy: [0, 0, 0]}", r"unknown sensor\(s\) \['camera'\]"),
        ("lidar: {xyz: [0, 0, 1", "not valid YAML"),
    ],
)
def test_bad_extrinsics_yaml(tmp_path, text, match):
    path = tmp_path / "e.yaml"
    path.write_text(text)
    with pytest.raises(ExtrinsicsError, match=match):
        read_extrinsics_yaml(path)


def test_extrinsics_yaml_orientations(tmp_path):
    path = tmp_path / "e.yaml"
    path.write_text(
        "lidar: {xyz: [0.1, 0, 0.8], rpy_deg: [0, 0, 90]}\n"
        "imu: {xyz: [0, 0, 0.2], quaternion: [0, 0, 0.7071067811865476, 0.7071067811865476]}\n"
    )
    got = read_extrinsics_yaml(path)
    want = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]], float)  # yaw +90 deg
    np.testing.assert_allclose(got["lidar"][:3, :3], want, atol=1e-12)
    np.testing.assert_allclose(got["imu"][:3, :3], want, atol=1e-12)
    np.testing.assert_allclose(got["lidar"][:3, 3], [0.1, 0, 0.8])


def test_imu_sample_period():
    spec = FrontendSpec.nominal({}, lambda r: None)
    assert imu_sample_period(spec, 20) == 1.0 / 200.0  # the simulator's: unchanged
    assert imu_sample_period(spec, 3) == pytest.approx(0.1 / 3)  # 3 samples cover a scan
