"""The whole filter, fed from outside, when the wheels spin and the robot does not move.

The robot stands in the box room (conftest) while its encoders count 5 cm per scan, as a
wheel spinning on a ramp it cannot climb does (Ramp30, docs/vineslam.md); the gyro reads
nothing. The scans, all from the same place, contradict the wheels.
"""

import math

import numpy as np

from slamgym.evaluation.frontends import FrontendSpec
from slamgym.evaluation.frontends.vineslam import VineSlam
from slamgym.sensors.lidar import LidarConfig

PHANTOM_M = 0.05  # encoder travel per scan (0.5 m/s, the robot's cruise speed)


def _ranges(cast, T_bl, cfg: LidarConfig, pose: np.ndarray, rng) -> np.ndarray:
    T = pose @ T_bl
    d = cfg.directions() @ T[:3, :3].T
    r = cast(T[:3, 3], d) + rng.normal(0.0, 0.01, d.shape[:2])
    return np.where((r > cfg.min_range) & (r < cfg.max_range), r, 0.0).astype(np.float32)


def _spec(T_bl, cfg: LidarConfig) -> FrontendSpec:
    dirs, times = cfg.directions(), cfg.column_times

    def points(ranges):
        rows, cols = np.nonzero(ranges > 0)
        return dirs[rows, cols] * ranges[rows, cols, None].astype(float), times[cols], rows

    return FrontendSpec.nominal({"lidar": T_bl, "imu": np.eye(4)}, points)


def _drive(cast, T_bl, scans: int, phantom: float, **kw) -> list[np.ndarray]:
    """The filter's estimates (odom<-base_link) while the robot stands at the room's origin
    and the wheels report ``phantom`` m per scan forward."""
    cfg, rng = LidarConfig(), np.random.default_rng(3)
    spec = _spec(T_bl, cfg)
    fe = VineSlam(prior="wheel", particles=60, seed=0, **kw)
    fe.reset(spec)
    imu = np.zeros((20, 10))
    imu[:, 5], imu[:, 6] = 9.81, 1.0  # at rest: gravity up, level orientation
    empty = np.zeros((cfg.rings, cfg.columns), np.float32)  # the reset observation's
    wheel_turn = phantom / spec.wheel_radius
    out = []
    for k in range(scans + 1):
        lidar = empty if k == 0 else _ranges(cast, T_bl, cfg, np.eye(4), rng)
        obs = {"lidar": lidar, "imu": imu, "wheels": np.full(2, k * wheel_turn)}
        out.append(fe.update(obs, k * spec.lidar_period))
    return out


def test_spinning_wheels_do_not_carry_the_filter_away(room_cast, lidar_extrinsic):
    """30 scans of 5 cm the robot never drives (1.5 m in all): the map holds the estimate
    within 0.15 m of where the robot stands (measured: 0.10 m, reached in the first 5 scans,
    then held). Without the slip evidence in the proposal (``slip_gain=0``, the code before)
    the cloud, 7.5 mm wide along x, followed the wheels 1.02 m (68 % of the phantom)."""
    poses = _drive(room_cast, lidar_extrinsic, 30, PHANTOM_M)
    x = np.array([T[0, 3] for T in poses])
    assert x[-1] < 0.15, x[-1]
    assert np.abs(x).max() < 0.2, np.abs(x).max()
    yaw = math.degrees(math.atan2(poses[-1][1, 0], poses[-1][0, 0]))
    assert abs(yaw) < 1.0, yaw
