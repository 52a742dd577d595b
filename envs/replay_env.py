"""BagReplayEnv: a recorded bag streamed through SlamEnv's observation and info interface.

``BagReplayEnv(path)`` plays a bag with slamgym's topic layout (:mod:`slamgym.rosbag.messages`,
as ``slamgym record`` writes it) one LiDAR revolution per step, so
:class:`~slamgym.evaluation.wrappers.SlamEvaluation` and every front-end run on it unchanged.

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
"""

from __future__ import annotations

import os
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from slamgym import constants as C
from slamgym.rosbag import messages as M
from slamgym.rosbag.errors import BagError
from slamgym.rosbag.reader import BagReader
from slamgym.sensors.encoders import WheelEncoders
from slamgym.sensors.imu import Imu, ImuConfig
from slamgym.sensors.lidar import LidarConfig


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
        ranges = np.asarray(ranges)
        shape = (self.config.rings, self.config.columns)
        if ranges.shape != shape:
            raise ValueError(f"ranges must have shape {shape}, got {ranges.shape}")
        rows, cols = np.nonzero(ranges > 0)
        pts = self.directions[rows, cols] * ranges[rows, cols].astype(np.float64)[:, None]
        if self.driver_offsets is not None:
            pts[:, 2] += self.driver_offsets[rows]
        return pts, self.column_times[cols], rows


class BagReplayEnv(gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, path: str | os.PathLike) -> None:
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
        self.action_space = spaces.Box(
            low=np.array([-C.MAX_LINEAR_SPEED, -C.MAX_ANGULAR_SPEED], dtype=np.float32),
            high=np.array([C.MAX_LINEAR_SPEED, C.MAX_ANGULAR_SPEED], dtype=np.float32),
            dtype=np.float32,
        )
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
        self._steps = None
        self._count = 0
        self._image = None

    def lidar_points(self, ranges: np.ndarray):
        """``(points (M,3) lidar frame, times (M,) s since scan start, rings (M,))``."""
        return self.lidar.points(ranges)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._steps = self.bag.steps(self._k, self._period_ns)
        self._count = 0
        self._image = None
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

    def step(self, action):
        if self._steps is None:
            raise RuntimeError("BagReplayEnv.step() called before reset(); call env.reset() first")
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

    def _observe(self, s, ranges, imu, imu_time, frames) -> tuple[dict[str, Any], dict]:
        obs = {"lidar": ranges, "imu": imu, "wheels": s.wheels.copy()}
        if self.has_intensity:
            obs["lidar_intensity"] = self._intensity
        R = s.gt_pose[:3, :3]
        info = {
            "time": s.end_ns * 1e-9,
            "ground_truth": {
                "pose": s.gt_pose,
                "linear_velocity": R @ s.gt_twist[0],
                "angular_velocity": R @ s.gt_twist[1],
            },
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
