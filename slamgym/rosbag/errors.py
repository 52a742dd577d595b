"""The rosbag package's exception classes: every one is a :class:`BagError`."""

from __future__ import annotations


class BagError(ValueError):
    """A bag that cannot be written or read as a slamgym sequence.

    The message names the problem: the path, the topic, the type found and the type expected,
    the missing field or the first unreadable message.
    """


class MissingTopicError(BagError):
    """A topic the replay needs (or was told to read) is not in the bag; the message lists the
    bag's topics and their types."""


class UnsupportedMessageError(BagError):
    """A topic's message type is not one slamgym reads for that role (e.g. a LaserScan given as
    the LiDAR); the message names the types it accepts."""


class ExtrinsicsError(BagError):
    """A sensor's base_link<-sensor transform is neither in ``/tf_static`` nor in the
    ``--extrinsics`` YAML, or that YAML is malformed."""


class GroundTruthError(BagError):
    """No ground truth, or ground truth that does not cover the scans' time span."""
