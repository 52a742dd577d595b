"""The front-end contract, defined in the core (:mod:`slamgym.frontend`) so that layers below
the evaluation can build and drive front-ends; re-exported here, where the front-ends live."""

from slamgym.frontend import Frontend, FrontendSpec, LidarPoints, imu_sample_period, imu_samples

__all__ = ["Frontend", "FrontendSpec", "LidarPoints", "imu_sample_period", "imu_samples"]
