"""BagReplayEnv: a recorded bag streamed through SlamEnv's observation and info interface.

``BagReplayEnv(path)`` plays a bag with slamgym's topic layout (:mod:`slamgym.rosbag.messages`,
as ``slamgym record`` writes it) one LiDAR revolution per step, so
:class:`~slamgym.evaluation.wrappers.SlamEvaluation` and every front-end run on it unchanged.
``BagReplayEnv(path, layout)`` plays any ROS 1 or ROS 2 bag, its topics and LiDAR model named
by a :class:`~slamgym.rosbag.layout.BagLayout` (without one, a bag that is not slamgym's is read
with the default layout: its only PointCloud2 and Imu topics); see "Other bags" below.

**Action**: accepted and ignored (``Box(2,)`` as SlamEnv's): the robot's motion is in the bag.

**Observation**, as SlamEnv's: ``lidar`` (rings, columns) float32 ranges rebuilt from ``/scan``
(row = ``ring``, column from the per-point ``time``, range from the ``range`` field; exact for
slamgym's bags), ``imu`` (K, 10) float32 from the revolution's ``/imu/data`` samples,
``wheels`` (2,) float64 from ``/joint_states``, and ``camera`` (H, W, 3) uint8, the last JPEG
of ``/camera/compressed`` decoded (not bit-equal to the simulator's frame: JPEG is lossy; black
before the first frame, as a bag has no frame at reset), only if the bag has that topic.
The reset observation, as SlamEnv's: no returns, IMU zeros with the attitude at rest
(``slamgym.json``'s ``initial_imu_orientation_wxyz``, else the first sample's), the encoders at
the start.

**Info**: ``time`` (end of the revolution, s, from the bag's nanoseconds), ``ground_truth``
(``pose`` world<-base_link from ``/ground_truth/odom``; velocities turned into the world frame),
``imu_time`` (K,) s, ``camera_frames`` (``[(time, image)]``, with a camera). The simulator's
``diagnostics``, ``laps_completed`` and ``route_progress_m`` are not in a bag and not given.

**Episode end**: terminated after the bag's last scan.

**Calibration** (what :meth:`FrontendSpec.from_env` reads): ``extrinsics`` from ``/tf_static``;
``lidar.config``, ``imu.config`` and ``encoders`` from ``slamgym.json``'s ``config``, else the
data-sheet defaults (VLP-16, 200 Hz IMU, 4096-tick encoders); ``lidar_points(ranges)`` is
SlamEnv's conversion for that LiDAR configuration.

**Other bags** (:mod:`slamgym.rosbag.foreign`), where they differ from the above:

* ``lidar``: the range image of the cloud's points on the model's grid (row = ``ring`` or the
  nearest ring's elevation, column from ``time`` or the azimuth; :mod:`slamgym.rosbag.clouds`),
  and ``lidar_points`` of that observation gives the recorded points themselves (xyz as in the
  bag, each with its cell's ring and column firing time), not the grid's directions; any other
  ranges get the grid's directions;
* ``imu``: the samples stamped in the revolution, (K, 10) float32 with K varying from scan to
  scan (``Sequence`` space; K = 0 when none fell in it); ``imu.config.rate_hz`` is the bag's
  measured mean rate; the reset observation is one row, zeros with the attitude of the last
  sample before the first scan;
* no ``wheels``; with an odometry topic, ``odom``: odom<-base_link (4, 4) float64 of
  that topic at the revolution's end (interpolated), which the ``wheel`` front-end reads;
* ground truth from the layout's topic or TUM file, interpolated at the revolution's end, its
  velocities by differences; no camera, no ``lidar_intensity``;
* ``extrinsics`` from the ``--extrinsics`` YAML if given, else ``/tf_static``; the LiDAR, IMU
  and encoder calibration are the model's (no ``slamgym.json``); the scenario name is the
  bag's file name; episode end after the last cloud the ground truth covers.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from slamgym import constants as C
from slamgym.rosbag import messages as M
from slamgym.rosbag.errors import BagError
from slamgym.rosbag.foreign import ForeignBagReader
from slamgym.rosbag.layout import BagLayout
from slamgym.rosbag.reader import REQUIRED, BagReader
from slamgym.rosbag.record import METADATA_FILE
from slamgym.sensors.encoders import WheelEncoders
from slamgym.sensors.imu import Imu, ImuConfig
from slamgym.sensors.lidar import LidarConfig
from slamgym.sensors.lidar_points import check_ranges, ranges_to_points


class ScanGeometry:
    """The VLP-16's ranges <-> points conversion without a simulator (``Vlp16.points``'s)."""

    def __init__(self, config: LidarConfig, driver_offsets=None) -> None:
        self.config = config
        self.directions = config.directions()
        self.column_times = config.column_times
        # the recording's per-laser origin heights (m), added to z as Vlp16.points does
        self.driver_offsets = None if driver_offsets is None else np.asarray(driver_offsets, float)

    def points(self, ranges: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(points (M,3) float64 lidar frame, times (M,) s since scan start, rings (M,))``."""
        ranges = check_ranges(ranges, self.config)
        return ranges_to_points(ranges, self.directions, self.column_times, self.driver_offsets)


def is_slamgym_bag(path: str | os.PathLike) -> bool:
    """A rosbag2 folder written by ``slamgym record`` (its JSON, or all its topics)."""
    path = Path(path)
    if not path.is_dir():
        return False
    if (path / METADATA_FILE).exists():
        return True
    try:
        reader = BagReader(path)
    except BagError:
        return False
    reader.close()
    return all(t in reader.topics for t in REQUIRED)


class BagReplayEnv(gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, path: str | os.PathLike, layout: BagLayout | None = None) -> None:
        self.foreign = layout is not None or not is_slamgym_bag(path)
        self._steps = None
        self._count = 0
        self._image = None
        self._scan = None  # foreign: (range image, Revolution) of the last observation
        if self.foreign:
            self._init_foreign(path, layout or BagLayout())
            return
        self.bag = BagReader(path)
        meta = self.bag.metadata
        config = meta.get("config", {})
        lidar = LidarConfig(**config["lidar"]) if config.get("lidar") else LidarConfig()
        self.lidar = ScanGeometry(lidar, meta.get("lidar_driver_offsets_m"))
        self.imu = Imu(ImuConfig(**config["imu"]) if config.get("imu") else ImuConfig())
        self.encoders = WheelEncoders(int(config.get("encoder_ticks_per_rev", 4096)))
        self.extrinsics = self.bag.extrinsics
        self.scenario = meta.get("scenario", self.bag.path.name)
        self.laps = meta.get("laps")
        self.has_camera = M.CAMERA in self.bag.topics
        self._period_ns = M.to_ns(lidar.period)
        self._k = round(lidar.period * self.imu.config.rate_hz)
        if abs(self._k - lidar.period * self.imu.config.rate_hz) > 1e-9:
            raise BagError(
                f"IMU rate {self.imu.config.rate_hz} Hz x LiDAR period {lidar.period} s is not "
                "a whole number of samples per scan"
            )
        self.action_space = self._action_space()
        obs = {
            "lidar": spaces.Box(0.0, lidar.max_range, (lidar.rings, lidar.columns), np.float32),
            "imu": spaces.Box(-np.inf, np.inf, (self._k, 10), np.float32),
            "wheels": spaces.Box(-np.inf, np.inf, (2,), np.float64),
        }
        # a realistic recording's /scan intensity is the unit's calibrated reflectivity
        self.has_intensity = meta.get("lidar_intensity") == "calibrated_reflectivity"
        if self.has_intensity:
            obs["lidar_intensity"] = spaces.Box(0, 255, (lidar.rings, lidar.columns), np.uint8)
        if self.has_camera:
            cam = config.get("camera") or {"height": 800, "width": 800}
            obs["camera"] = spaces.Box(0, 255, (cam["height"], cam["width"], 3), np.uint8)
        self.observation_space = spaces.Dict(obs)

    @staticmethod
    def _action_space() -> spaces.Box:
        return spaces.Box(
            low=np.array([-C.MAX_LINEAR_SPEED, -C.MAX_ANGULAR_SPEED], dtype=np.float32),
            high=np.array([C.MAX_LINEAR_SPEED, C.MAX_ANGULAR_SPEED], dtype=np.float32),
            dtype=np.float32,
        )

    def _init_foreign(self, path, layout: BagLayout) -> None:
        self.bag = ForeignBagReader(path, layout)
        lidar = layout.lidar
        self.lidar = ScanGeometry(lidar)
        ns = self.bag.imu_ns
        rate = (len(ns) - 1) / ((ns[-1] - ns[0]) * 1e-9) if len(ns) > 1 else 1.0 / lidar.period
        self.imu = Imu(ImuConfig(rate_hz=float(rate)))
        self.encoders = WheelEncoders(4096)  # nominal: a foreign bag has no encoders
        self.extrinsics = self.bag.extrinsics
        self.scenario = Path(path).stem if Path(path).is_file() else Path(path).name
        self.laps = None
        self.has_camera = self.has_intensity = False
        self._period_ns = M.to_ns(lidar.period)
        self.action_space = self._action_space()
        obs = {
            "lidar": spaces.Box(0.0, lidar.max_range, (lidar.rings, lidar.columns), np.float32),
        }
        if self.bag.imu_topic is not None:
            obs["imu"] = spaces.Sequence(spaces.Box(-np.inf, np.inf, (10,), np.float32), stack=True)
        if self.bag.odom_topic is not None:
            obs["odom"] = spaces.Box(-np.inf, np.inf, (4, 4), np.float64)
        self.observation_space = spaces.Dict(obs)

    def lidar_points(self, ranges: np.ndarray):
        """``(points (M,3) lidar frame, times (M,) s since scan start, rings (M,))``; for a
        foreign bag's last observation, its recorded points."""
        if self._scan is not None and (
            ranges is self._scan[0] or np.array_equal(ranges, self._scan[0])
        ):
            rev = self._scan[1]
            return rev.xyz.copy(), self.lidar.column_times[rev.columns], rev.rings.copy()
        return self.lidar.points(ranges)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._count = 0
        self._image = None
        self._scan = None
        if self.foreign:
            return self._reset_foreign()
        self._steps = self.bag.steps(self._k, self._period_ns)
        try:
            start = next(self._steps)
        except StopIteration:
            raise BagError(f"{self.bag.path}: no start state (ground truth and encoders)") from None
        attitude = self.bag.metadata.get("initial_imu_orientation_wxyz")
        if attitude is None:
            attitude = start.imu[0, 6:10] if len(start.imu) else [1.0, 0.0, 0.0, 0.0]
        imu = np.zeros((self._k, 10), np.float32)
        imu[:, 6:10] = attitude
        ranges = np.zeros((self.lidar.config.rings, self.lidar.config.columns), np.float32)
        self._intensity = np.zeros(ranges.shape, np.uint8)
        period = self._period_ns * 1e-9
        imu_time = start.end_ns * 1e-9 - period + period / self._k * np.arange(self._k)
        return self._observe(start, ranges, imu, imu_time, frames=[])

    def _reset_foreign(self):
        self._steps = self.bag.steps()
        start = next(self._steps)  # the reader raises when no cloud is playable
        self._next = next(self._steps, None)
        imu = np.zeros((1, 10), np.float32)
        imu[0, 6:10] = start.imu[0, 6:10] if len(start.imu) else [1.0, 0.0, 0.0, 0.0]
        ranges = np.zeros((self.lidar.config.rings, self.lidar.config.columns), np.float32)
        return self._observe(start, ranges, imu, start.imu_ns[:1] * 1e-9, frames=[])

    def step(self, action):
        if self._steps is None:
            raise RuntimeError("BagReplayEnv.step() called before reset(); call env.reset() first")
        if self.foreign:
            return self._step_foreign()
        try:
            s = next(self._steps)
        except StopIteration:
            raise RuntimeError(
                f"{self.bag.path}: the bag's {self.bag.n_scans} scans are played; call reset()"
            ) from None
        self._count += 1
        c = self.lidar.config
        try:
            ranges, self._intensity = M.scan_images(s.scan, c.rings, c.columns, c.period)
        except BagError as exc:
            raise BagError(f"{self.bag.path}: the scan ending at {s.end_ns} ns: {exc}") from exc
        frames = [(ns * 1e-9, M.decode_image(msg)) for ns, msg in s.camera]
        obs, info = self._observe(s, ranges, s.imu.astype(np.float32), s.imu_ns * 1e-9, frames)
        terminated = self._count >= self.bag.n_scans
        return obs, 0.0, terminated, False, info

    def _step_foreign(self):
        s = self._next
        if s is None:
            raise RuntimeError(f"{self.bag.path}: every cloud is played; call reset()")
        self._next = next(self._steps, None)
        self._count += 1
        ranges = s.scan.range_image(self.lidar.config)
        self._scan = (ranges, s.scan)
        obs, info = self._observe(s, ranges, s.imu.astype(np.float32), s.imu_ns * 1e-9, [])
        return obs, 0.0, self._next is None, False, info

    def _observe(self, s, ranges, imu, imu_time, frames) -> tuple[dict[str, Any], dict]:
        obs = {"lidar": ranges}
        if "imu" in self.observation_space.spaces:
            obs["imu"] = imu
        if self.foreign:
            if s.odom is not None:
                obs["odom"] = s.odom
            lin, ang = s.gt_twist  # the world frame already
        else:
            obs["wheels"] = s.wheels.copy()
            R = s.gt_pose[:3, :3]
            lin, ang = R @ s.gt_twist[0], R @ s.gt_twist[1]
        if self.has_intensity:
            obs["lidar_intensity"] = self._intensity
        info = {
            "time": s.end_ns * 1e-9,
            "ground_truth": {"pose": s.gt_pose, "linear_velocity": lin, "angular_velocity": ang},
            "imu_time": np.asarray(imu_time, dtype=float),
        }
        if self.has_camera:
            if frames:
                self._image = frames[-1][1]
            elif self._image is None:
                h, w = self.observation_space["camera"].shape[:2]
                self._image = np.zeros((h, w, 3), np.uint8)  # no frame yet: black
            obs["camera"] = self._image
            info["camera_frames"] = frames
        return obs, info

    def close(self) -> None:
        self.bag.close()
