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
is where the robot was then, not at t = 0; the robot starts at rest, so the difference is the
few millimetres it can move in its first 0.1 s.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from kiss_icp.config import load_config
from kiss_icp.kiss_icp import KissICP

from slamgym.evaluation.frontends.base import Frontend, FrontendSpec


class KissIcpFrontend(Frontend):
    """KISS-ICP with an indoor configuration (a hall of ~40 m: ranges and voxels sized for it).

    Args: ``max_range`` / ``min_range`` (m) crop the points (min: the VLP-16's own minimum,
    drops hits on the rig), ``voxel_size`` (m) of the local map (source points: 1.5 x, kept
    frame: 0.5 x), ``deskew`` (motion compensation), ``max_points_per_voxel``,
    ``max_num_threads`` (1: one core, deterministic; 0: all cores).
    """

    name = "kiss-icp"

    def __init__(
        self,
        max_range: float = 40.0,
        min_range: float = 0.9,
        voxel_size: float = 0.5,
        deskew: bool = True,
        max_points_per_voxel: int = 20,
        max_num_threads: int = 1,
    ) -> None:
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

    def update(self, obs: dict[str, Any], time: float) -> np.ndarray:
        if self.odometry is None:
            raise RuntimeError("KissIcpFrontend.update() before reset(spec)")
        points, times, _ = self.spec.lidar_points(obs["lidar"])
        if len(points) == 0:  # the reset observation has no revolution yet
            return self._pose.copy()
        self.odometry.register_frame(points, times / self.spec.lidar_period)
        self._pose = self._T_bl @ self.odometry.last_pose @ self._T_bl_inv
        return self._pose.copy()

    def config(self) -> dict[str, Any]:
        out = {"name": self.name, "kiss_icp": self._cfg.model_dump()}
        out["kiss_icp"].pop("out_dir", None)  # the package's own CLI output folder, unused
        out["timestamps"] = "per-point firing time / lidar period (kiss-icp normalises to [0, 1])"
        if self.spec is not None:
            out["extrinsic_base_link_lidar"] = self._T_bl.tolist()
        return out
