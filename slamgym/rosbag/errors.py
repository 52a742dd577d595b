"""The rosbag package's one exception class."""

from __future__ import annotations


class BagError(ValueError):
    """A bag that cannot be written or read as a slamgym sequence.

    The message names the problem: the path, the topic, the type found and the type expected,
    the missing field or the first unreadable message.
    """
