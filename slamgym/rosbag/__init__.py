"""ROS bags: record an episode with the seed's topics (rosbag2, MCAP), read it back, and read
ROS 1 / ROS 2 bags recorded elsewhere.

* :mod:`slamgym.rosbag.messages`: topics, types, frames and the message builders / parsers;
* :mod:`slamgym.rosbag.record`: the bag writer (atomic: ``OUT.partial`` until complete);
* :mod:`slamgym.rosbag.reader`: open, check and stream a bag of slamgym's layout;
* :mod:`slamgym.rosbag.layout`: the topics and LiDAR model of another bag (``BagLayout``);
* :mod:`slamgym.rosbag.foreign`: read such a bag (rosbags' AnyReader), with
  :mod:`~slamgym.rosbag.clouds` (PointCloud2 -> revolution, ring / time rebuilt),
  :mod:`~slamgym.rosbag.poses` (truth and odometry streams), :mod:`~slamgym.rosbag.extrinsics`
  (``/tf_static`` or YAML).

Above the core: ``slamgym record`` drives an episode into the writer
(:mod:`slamgym.agents.record`), :class:`slamgym.envs.replay_env.BagReplayEnv` plays a bag back
as an env, and ``slamgym replay`` scores front-ends on it (:mod:`slamgym.evaluation.replay`).

Uses the rosbags library (pure Python): no ROS installation needed.
"""

from slamgym.rosbag.errors import (
    BagError,
    ExtrinsicsError,
    GroundTruthError,
    MissingTopicError,
    UnsupportedMessageError,
)

__all__ = [
    "BagError",
    "ExtrinsicsError",
    "GroundTruthError",
    "MissingTopicError",
    "UnsupportedMessageError",
]
