"""KISS-ICP (PRBonn, v1.x) as a front-end: LiDAR-only odometry with per-point deskewing.

Frames: KISS-ICP estimates lidar_0<-lidar(t), the LiDAR's motion since its first scan. The
benchmark wants base_link's, so the estimate is conjugated with the extrinsic
T_bl = base_link<-lidar:  odom<-base_link(t) = T_bl  lidar_0<-lidar(t)  T_bl^-1.

Time: every point comes in the sensor frame at its own firing time. KISS-ICP 1.3 min-max
normalises the per-point timestamps of a frame to [0, 1] itself and deskews every point, with
its constant-velocity guess, into the frame of the latest point, i.e. the end of the
revolution, which is the ``time`` of the observation. We pass times / period (the usual 0..1
convention); the scale does not change the result.

The first scan ends 0.1 s after the start, so KISS-ICP's origin (lidar at the end of scan 1)
is where the robot was then, not at t = 0, and that scan is not deskewed (no motion guess yet);
the robot starts at rest, so both cost the few millimetres it can move in its first 0.1 s.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from kiss_icp.config import load_config
from kiss_icp.kiss_icp import KissICP
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends.base import (
    Frontend,
    FrontendSpec,
    imu_sample_period,
    imu_samples,
)
from slamgym.evaluation.frontends.loam.deskew import ImuRotation
from slamgym.evaluation.frontends.wheel import WheelOdometry

PREDICTIONS = ("constant-velocity", "wheel", "wheel-imu")


class KissIcpFrontend(Frontend):
    """KISS-ICP with an indoor configuration for the 48 m x 32 m hall.

    Args: ``max_range`` / ``min_range`` (m) crop the points (min: the VLP-16's own minimum),
    ``voxel_size`` (m) of the local map (registered points: 1.5 x, kept frame: 0.5 x),
    ``deskew`` (motion compensation), ``max_points_per_voxel``, ``max_num_threads``
    (1: one core, as the benchmark is timed; 0: all cores).

    ``prediction``: the motion that both deskews the scan and starts ICP: KISS-ICP's own
    ``"constant-velocity"``, ``"wheel"`` (the encoders' motion over the revolution) or
    ``"wheel-imu"`` (the gyro's 3-D rotation over it, with the encoders' distance along the
    half-way heading). ``crop_below`` (m, base_link z): drop the points below that height before
    registration (None: keep them). Both are off by default, so the benchmark's ``kiss-icp`` is
    the package as it is; slamgym-pgo's odometry uses them. docs/frontends.md has the
    measurements behind the defaults and both options.
    """

    name = "kiss-icp"

    def __init__(
        self,
        max_range: float = 40.0,
        min_range: float = 0.9,
        voxel_size: float = 1.0,
        deskew: bool = True,
        max_points_per_voxel: int = 20,
        max_num_threads: int = 1,
        prediction: str = "constant-velocity",
        crop_below: float | None = None,
    ) -> None:
        if prediction not in PREDICTIONS:
            raise ValueError(
                f"prediction = {prediction!r}; expected one of {', '.join(PREDICTIONS)}"
            )
        if crop_below is not None and not np.isfinite(crop_below):
            raise ValueError(f"crop_below = {crop_below!r}; expected a height in m or None")
        self.prediction = prediction
        self.crop_below = None if crop_below is None else float(crop_below)
        cfg = load_config(None)
        cfg.data.max_range = float(max_range)
        cfg.data.min_range = float(min_range)
        cfg.data.deskew = bool(deskew)
        cfg.mapping.voxel_size = float(voxel_size)
        cfg.mapping.max_points_per_voxel = int(max_points_per_voxel)
        cfg.registration.max_num_threads = int(max_num_threads)
        self._cfg = cfg
        self.spec: FrontendSpec | None = None
        self.odometry: KissICP | None = None
        self._pose = np.eye(4)

    def reset(self, spec: FrontendSpec) -> None:
        self.spec = spec
        self.odometry = KissICP(self._cfg)  # fresh map, threshold and motion model
        self._T_bl = np.asarray(spec.extrinsics["lidar"], dtype=float)  # base_link<-lidar
        self._T_bl_inv = np.linalg.inv(self._T_bl)
        self._pose = np.eye(4)
        self._wheel = None
        if self.prediction == "wheel-imu":
            if "imu" not in spec.extrinsics:
                raise KeyError("kiss-icp with prediction='wheel-imu' needs the IMU's extrinsic")
            self._R_bi = np.asarray(spec.extrinsics["imu"], dtype=float)[:3, :3]  # base<-imu
        if self.prediction in ("wheel", "wheel-imu"):
            self._wheel = WheelOdometry()
            self._wheel.reset(spec)
            self._wheel_prev = np.eye(4)

    def update(self, obs: dict[str, Any], time: float) -> np.ndarray:
        if self.odometry is None:
            raise RuntimeError("KissIcpFrontend.update() before reset(spec)")
        if self._wheel is not None:
            wheel_prev, self._wheel_prev = self._wheel_prev, self._wheel.update(obs, time).copy()
        points, times, _ = self.spec.lidar_points(obs["lidar"])
        if len(points) == 0:  # the reset observation has no revolution yet
            return self._pose.copy()
        if self.crop_below is not None:
            keep = points @ self._T_bl[2, :3] + self._T_bl[2, 3] >= self.crop_below
            points, times = points[keep], times[keep]
        if self._wheel is not None:  # the encoders' motion over this revolution, lidar frame
            step = np.linalg.inv(wheel_prev) @ self._wheel_prev
            if self.prediction == "wheel-imu":
                step = self._with_gyro(step, obs)
            self.odometry.last_delta = self._T_bl_inv @ step @ self._T_bl
        self.odometry.register_frame(points, times / self.spec.lidar_period)
        self._pose = self._T_bl @ self.odometry.last_pose @ self._T_bl_inv
        return self._pose.copy()

    def _with_gyro(self, step: np.ndarray, obs: dict[str, Any]) -> np.ndarray:
        """The encoders' planar ``step`` (base_link) with the gyro's 3-D rotation over the
        revolution and the encoders' distance along its half-way heading."""
        imu = imu_samples(
            obs, "kiss-icp with prediction='wheel-imu' needs obs['imu'] (K, 10)", True
        )
        if len(imu) == 0:  # no sample in this revolution: the encoders' planar step
            return step
        spec = self.spec
        dt = imu_sample_period(spec, len(imu))
        R = ImuRotation(imu[:, :3] @ self._R_bi.T, dt, spec.lidar_period).end
        half = Rotation.from_rotvec(Rotation.from_matrix(R).as_rotvec() / 2.0)
        out = np.eye(4)
        out[:3, :3] = R
        out[:3, 3] = math.copysign(np.linalg.norm(step[:2, 3]), step[0, 3]) * half.apply([1, 0, 0])
        return out

    def requires(self) -> frozenset[str]:
        extra = {"constant-velocity": (), "wheel": ("wheels",), "wheel-imu": ("wheels", "imu")}
        return frozenset({"lidar", *extra[self.prediction]})

    def config(self) -> dict[str, Any]:
        out = {"name": self.name, "kiss_icp": self._cfg.model_dump()}
        out["kiss_icp"].pop("out_dir", None)  # the package's own CLI output folder, unused
        out["prediction"] = self.prediction
        out["crop_below"] = self.crop_below
        out["timestamps"] = "per-point firing time / lidar period (kiss-icp normalises to [0, 1])"
        if self.spec is not None:
            out["extrinsic_base_link_lidar"] = self._T_bl.tolist()
        return out
