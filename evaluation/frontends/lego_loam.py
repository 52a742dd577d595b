"""LeGO-LOAM (Shan and Englot, IROS 2018) as a whole system: the ``lego-loam`` front-end.

Per scan (``update``):

1. odometry: the ``lidar-inertial`` front-end (LeGO-LOAM's imageProjection and
   featureAssociation: range image, ground, segmentation, features, two-step scan-to-scan LM,
   with the gyro's rotation as the deskew and the initial guess, as featureAssociation uses the
   IMU whenever one publishes; ``imu=False``: the LiDAR-only ``lidar``) gives odom <- scan and
   the scan's corner (less sharp), surface (less flat) and outlier clouds, deskewed to the
   revolution's end;
2. mapping, once ``mapping_interval`` s (LeGO-LOAM's 0.3 s) have passed since the last
   (``lego.scan_to_map``, ``lego.local_map``, ``lego.keyframes``): the clouds voxelised (corners
   0.2 m, surfaces + outliers 0.4 m); the pose predicted from the last mapped pose and the
   odometry since; the local map of the keyframes within 50 m; 6-DOF scan-to-map
   Gauss-Newton with the degeneracy projection (threshold 100); a keyframe into iSAM2 when 0.3 m
   from the last; the IMU's roll and pitch blended in with LeGO-LOAM's weight 0.002
   (``lego.attitude``); optionally an ICP loop closure (``lego.loop_closure``, off by default
   as in LeGO-LOAM's ``loopClosureEnableFlag``);
3. output (``lego.fusion``, LeGO-LOAM's transformFusion): the last mapped pose composed with the
   odometry since it, at scan rate, reported for base_link.

Frames: everything runs in the scan frame (the LiDAR origin with base_link's axes) as ``lidar``
does; map = the scan frame at the first scan; the output is E (map <- scan) E^-1 with E the
LiDAR's offset on base_link, so odom = base_link at the start.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from slamgym.evaluation.frontends.base import Frontend, FrontendSpec
from slamgym.evaluation.frontends.lego import attitude, loop_closure
from slamgym.evaluation.frontends.lego.fusion import TransformFusion
from slamgym.evaluation.frontends.lego.keyframes import Keyframe, KeyframeGraph
from slamgym.evaluation.frontends.lego.local_map import SurroundingMap, voxel_down
from slamgym.evaluation.frontends.lego.scan_to_map import register
from slamgym.evaluation.frontends.lidar import LidarOdometry
from slamgym.evaluation.frontends.lidar_inertial import LidarInertialOdometry

_EPS = 1e-6  # s; scan times are sums of 0.1 s steps


class LegoLoam(Frontend):
    """LeGO-LOAM: ``lidar-inertial`` odometry plus mapping (see the module docstring).

    Args (units): ``mapping_interval`` (s), ``keyframe_distance`` (m), ``map_radius`` (m),
    ``corner_voxel``, ``surface_voxel`` (m), ``mapping_iterations``, ``degeneracy_threshold``
    (mapping's eigenvalue threshold), ``loop_closure`` (bool), ``imu`` (True, the default: the
    odometry is ``lidar-inertial``; False: ``lidar``, no IMU in the odometry),
    ``imu_attitude_weight`` (0: no IMU attitude blending), ``odometry_options``: keyword
    arguments of the odometry front-end (``wall_planes`` False unless given: LeGO-LOAM's).
    """

    name = "lego-loam"

    def __init__(
        self,
        mapping_interval: float = 0.3,
        keyframe_distance: float = 0.3,
        map_radius: float = 50.0,
        corner_voxel: float = 0.2,
        surface_voxel: float = 0.4,
        mapping_iterations: int = 10,
        degeneracy_threshold: float = 100.0,
        loop_closure: bool = False,
        imu: bool = True,
        imu_attitude_weight: float = attitude.LEGO_WEIGHT,
        odometry_options: dict[str, Any] | None = None,
    ) -> None:
        self.params = {
            "mapping_interval": float(mapping_interval),
            "keyframe_distance": float(keyframe_distance),
            "map_radius": float(map_radius),
            "corner_voxel": float(corner_voxel),
            "surface_voxel": float(surface_voxel),
            "mapping_iterations": int(mapping_iterations),
            "degeneracy_threshold": float(degeneracy_threshold),
            "loop_closure": bool(loop_closure),
            "imu": bool(imu),
            "imu_attitude_weight": float(imu_attitude_weight),
        }
        for key in ("keyframe_distance", "map_radius", "corner_voxel", "surface_voxel"):
            if not self.params[key] > 0:
                raise ValueError(f"{key} must be > 0, got {self.params[key]!r}")
        if not 0.0 <= self.params["imu_attitude_weight"] <= 1.0:
            raise ValueError(f"imu_attitude_weight must be in [0, 1], got {imu_attitude_weight!r}")
        if self.params["mapping_interval"] < 0 or self.params["mapping_iterations"] < 1:
            raise ValueError(
                f"mapping_interval must be >= 0 s and mapping_iterations >= 1, got "
                f"{mapping_interval!r}, {mapping_iterations!r}"
            )
        # LeGO-LOAM's featureAssociation: edges alone in the x, y, yaw step (the mapping has
        # the walls); ``lidar`` adds wall planes by default
        self.odometry_options = {"wall_planes": False, **(odometry_options or {})}
        odometry = LidarInertialOdometry if self.params["imu"] else LidarOdometry
        self.odometry = odometry(**self.odometry_options)
        self.spec: FrontendSpec | None = None

    def reset(self, spec: FrontendSpec) -> None:
        p = self.params
        self.spec = spec
        self.odometry.reset(spec)
        self.E = np.eye(4)
        self.E[:3, 3] = np.asarray(spec.extrinsics["lidar"], dtype=float)[:3, 3]
        self.E_inv = np.linalg.inv(self.E)
        self.keyframes = KeyframeGraph(p["keyframe_distance"])
        self.local_map = SurroundingMap(
            self.keyframes, p["map_radius"], corner_voxel=p["corner_voxel"],
            surface_voxel=p["surface_voxel"],
        )  # fmt: skip
        self.fusion = TransformFusion()
        self._last_mapping: float | None = None
        self.last_registration = None
        self._closures: list[tuple[int, int, np.ndarray]] = []  # (old, newest, old <- newest)
        self._pose = np.eye(4)  # map <- scan, the latest output
        self._R_bi = np.asarray(spec.extrinsics.get("imu", np.eye(4)), dtype=float)[:3, :3]
        self._up_map: np.ndarray | None = None  # gravity's up in the map frame (first scan)

    def update(self, obs: dict[str, Any], time: float) -> np.ndarray:
        if self.spec is None:
            raise RuntimeError(f"{type(self).__name__}.update() before reset(spec)")
        odo = self.odometry
        scans = odo.scans
        odo.update(obs, time)
        if odo.scans == scans:  # no scan in this observation (the reset one)
            return self.E @ self._pose @ self.E_inv
        odom_pose = odo.scan_pose
        due = self._last_mapping is None or (
            time - self._last_mapping >= self.params["mapping_interval"] - _EPS
        )
        if due:
            self._map(odom_pose, time, self._imu_up(obs))
        self._pose = self.fusion.fuse(odom_pose)
        return self.E @ self._pose @ self.E_inv

    def _imu_up(self, obs: dict[str, Any]) -> np.ndarray | None:
        """Gravity's up in this scan's frame from the IMU's last orientation (None: no IMU or
        blending off)."""
        if self.params["imu_attitude_weight"] <= 0 or "imu" not in obs:
            return None
        imu = np.asarray(obs["imu"], dtype=np.float64)
        if imu.ndim != 2 or imu.shape[1] != 10 or not len(imu) or not np.any(imu[-1, 6:]):
            return None
        return attitude.up_in_scan(imu[-1, 6:10], self._R_bi)

    def _map(self, odom_pose: np.ndarray, time: float, up: np.ndarray | None = None) -> None:
        """One mapOptimization step for the scan just odometered (``up``: the IMU's)."""
        p = self.params
        self._last_mapping = time
        edges, surfaces, outliers = self.odometry.last_clouds()
        corners = voxel_down(edges, p["corner_voxel"])
        surf = voxel_down(surfaces, p["surface_voxel"])
        outliers = voxel_down(outliers, p["surface_voxel"])
        surf_total = voxel_down(np.r_[surf, outliers], p["surface_voxel"])
        predicted = self.fusion.fuse(odom_pose)  # transformAssociateToMap
        pose = predicted
        if len(self.keyframes):
            local = self.local_map.build(predicted[:3, 3])
            self.last_registration = register(
                predicted, corners, surf_total, local, p["mapping_iterations"],
                p["degeneracy_threshold"],
            )  # fmt: skip
            pose = self.last_registration.pose
            if up is not None and self._up_map is not None and self.last_registration.updated:
                # transformUpdate: roll and pitch a little towards the IMU's
                pose = attitude.blend(pose, up, self._up_map, p["imu_attitude_weight"])
        if up is not None and self._up_map is None:
            self._up_map = up  # the map frame is this (the first) scan's
        frame = Keyframe(corners, surf, outliers, float(time))
        if self.keyframes.consider(pose, frame):
            pose = self.keyframes.poses[-1]
            if p["loop_closure"]:
                closure = loop_closure.close(self.keyframes, float(time))
                if closure is not None:
                    self.keyframes.add_loop(
                        closure.newest, closure.candidate, closure.T, closure.fitness
                    )
                    self.local_map.poses_changed()
                    T_old_new = np.linalg.inv(closure.T)
                    self._closures.append((closure.candidate, closure.newest, T_old_new))
                    pose = self.keyframes.poses[-1]
        self.fusion.mapped(pose, odom_pose)

    def requires(self) -> frozenset[str]:
        return frozenset({"lidar", "imu"} if self.params["imu"] else {"lidar"})

    def config(self) -> dict[str, Any]:
        out = {"name": self.name, **self.params, "odometry": self.odometry.config()}
        out["frame"] = "map = scan frame (base_link axes at the LiDAR origin) at the first scan"
        return out

    def loop_closures(self) -> list[tuple[float, float, np.ndarray]]:
        """Accepted closures as (stamp_i, stamp_j, 4x4 base_link_i <- base_link_j), i the old
        keyframe (the bench judges them against the ground truth after the run)."""
        frames = self.keyframes.frames
        return [
            (frames[i].time, frames[j].time, self.E @ T @ self.E_inv) for i, j, T in self._closures
        ]

    def keyframe_poses(self) -> np.ndarray:
        """The optimised keyframe poses (K, 4, 4), odom <- base_link."""
        return self.E @ self.keyframes.poses @ self.E_inv
