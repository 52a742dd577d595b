"""ROS 2 bags (rosbag2, MCAP storage) with the seed's topics: record an episode, read it back.

* :mod:`slamgym.rosbag.messages`: topics, types, frames and the message builders / parsers;
* :mod:`slamgym.rosbag.record`: ``slamgym record`` (atomic: ``OUT.partial`` until complete);
* :mod:`slamgym.rosbag.reader`: open, check and stream a bag;
* :mod:`slamgym.rosbag.replay`: ``slamgym replay``, front-ends on a bag, bench-style tables;
* the replay env is :class:`slamgym.envs.replay_env.BagReplayEnv`.

Uses the rosbags library (pure Python): no ROS installation needed.
"""

from slamgym.rosbag.errors import BagError

__all__ = ["BagError"]
