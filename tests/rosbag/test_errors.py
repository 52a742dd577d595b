"""Bad bags give a BagError naming the problem: truncated, corrupt, missing topic, wrong type."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from rosbags.rosbag2 import StoragePlugin, Writer

from slamgym.envs.replay_env import BagReplayEnv
from slamgym.rosbag import BagError
from slamgym.rosbag import messages as M
from slamgym.rosbag.reader import BagReader


def _play(path) -> int:
    env = BagReplayEnv(path)
    env.reset()
    n, done = 0, False
    while not done:
        _, _, done, _, _ = env.step(np.zeros(2))
        n += 1
    return n


def _copy(recorded, tmp_path):
    src = recorded[0]
    dst = tmp_path / src.name
    shutil.copytree(src, dst)
    return dst, dst / f"{src.name}.mcap"


def test_truncated_bag(recorded, tmp_path):
    bag, mcap = _copy(recorded, tmp_path)
    data = mcap.read_bytes()
    mcap.write_bytes(data[: len(data) // 2])  # a copy cut short
    with pytest.raises(BagError, match="truncated or corrupt"):
        _play(bag)


def test_corrupt_bag(recorded, tmp_path):
    bag, mcap = _copy(recorded, tmp_path)
    data = bytearray(mcap.read_bytes())
    mid = len(data) // 2
    data[mid : mid + 4096] = np.random.default_rng(0).integers(0, 256, 4096, np.uint8).tobytes()
    mcap.write_bytes(bytes(data))
    # rosbags writes MCAP without CRCs: what the garbage hits decides which check sees it, but
    # some check must, and its message names the bag and the corrupt place
    with pytest.raises(BagError, match="corrupt") as err:
        _play(bag)
    assert str(err.value).startswith(str(bag))


def test_missing_files(recorded, tmp_path):
    bag, mcap = _copy(recorded, tmp_path)
    (bag / "metadata.yaml").unlink()
    with pytest.raises(BagError, match="no metadata.yaml"):
        BagReader(bag)
    with pytest.raises(BagError, match="no such bag"):
        BagReader(tmp_path / "nothing")


def _bag(path, topics: dict[str, str]) -> None:
    """A bag with these (topic: type) connections and no messages."""
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        for topic, msgtype in topics.items():
            w.add_connection(topic, msgtype, typestore=M.TYPESTORE)


def test_missing_topic(tmp_path):
    topics = dict(M.TOPIC_TYPES)
    del topics[M.IMU]
    _bag(tmp_path / "b", topics)
    with pytest.raises(BagError, match=r"no /imu/data topic \(sensor_msgs/msg/Imu\)"):
        BagReader(tmp_path / "b")


def test_wrong_type(tmp_path):
    topics = dict(M.TOPIC_TYPES)
    topics[M.IMU] = "std_msgs/msg/String"
    _bag(tmp_path / "b", topics)
    with pytest.raises(
        BagError, match="/imu/data has type std_msgs/msg/String; expected sensor_msgs/msg/Imu"
    ):
        BagReader(tmp_path / "b")


def test_scan_without_ring_and_time():
    fields = [f for f in M.POINT_FIELDS if f.name in ("x", "y", "z", "intensity")]
    msg = M.T["sensor_msgs/msg/PointCloud2"](
        header=M._header(0, "lidar"),
        height=1,
        width=0,
        fields=fields,
        is_bigendian=False,
        point_step=16,
        row_step=0,
        data=np.zeros(0, np.uint8),
        is_dense=True,
    )
    with pytest.raises(BagError, match=r"without field\(s\) \['ring', 'time'\]"):
        M.range_image(msg, 16, 1800, 0.1)
