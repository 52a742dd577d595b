"""KISS-SLAM (PRBonn, kiss-slam 0.0.x) as a front-end: KISS-ICP odometry cut into local maps,
loop closures between local maps from map_closures (BEV density images, ORB features) verified
by point-to-plane ICP and voxel overlap, and a g2o pose graph of the local maps' key poses.

Frames and time: as :mod:`slamgym.evaluation.frontends.kiss_icp` (KISS-SLAM runs KISS-ICP on the
LiDAR's points, per-point time / lidar period; its poses are lidar_0<-lidar and are conjugated
with base_link<-lidar). KISS-SLAM restarts its odometry at every local map, so the current
estimate is the latest local map's (optimised) key pose composed with the odometry since it:
causal, what the system believes at the time of the scan (its offline ``fine_grained_optimization``
is never used).

Closures: :meth:`KissSlamFrontend.loop_closures` lists the accepted ones as
``(stamp_i, stamp_j, T_i_j)``: the stamps of the two local maps' key poses (the scan that opened
each map) and the 4x4 base_link_i<-base_link_j the closure asserted.
"""

from __future__ import annotations

import contextlib
import io
from typing import Any

import numpy as np

from slamgym.evaluation.frontends.base import Frontend, FrontendSpec


def _slam_class():
    """KissSLAM with the closure's relative pose kept (the package stores only the ids)."""
    from kiss_slam.slam import KissSLAM

    class _Recording(KissSLAM):
        def compute_closures(self, query_id, query):
            is_good, source_id, target_id, pose = self.closer.compute(
                query_id, query, self.local_map_graph
            )
            if is_good:  # as KissSLAM.compute_closures, plus the record
                self.closures.append((source_id, target_id))
                self.closure_poses.append((int(target_id), int(source_id), np.array(pose)))
                self.optimizer.add_factor(source_id, target_id, pose, np.eye(6))
                self.optimize_pose_graph()

    return _Recording


class KissSlamFrontend(Frontend):
    """KISS-SLAM with an indoor configuration for the 48 m x 32 m hall.

    Args: ``max_range`` / ``min_range`` / ``voxel_size`` (m) of its KISS-ICP odometry, the same
    as the ``kiss-icp`` front-end's; ``splitting_distance`` (m) travelled per local map (short
    indoors: the package's 100 m is for city drives, see docs/frontends.md); ``local_map_voxel``
    (m) of the local maps that are matched; ``overlap_threshold`` (voxel overlap after ICP
    required to accept); ``max_num_threads`` (1: one core, as the benchmark is timed).
    """

    name = "kiss-slam"

    def __init__(
        self,
        max_range: float = 40.0,
        min_range: float = 0.9,
        voxel_size: float = 1.0,
        splitting_distance: float = 15.0,
        local_map_voxel: float = 0.5,
        overlap_threshold: float = 0.4,
        max_num_threads: int = 1,
    ) -> None:
        from kiss_slam.config.config import load_config

        for key, value in (
            ("max_range", max_range),
            ("voxel_size", voxel_size),
            ("splitting_distance", splitting_distance),
            ("local_map_voxel", local_map_voxel),
        ):
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"{key} = {value!r}; expected a positive length in metres")
        cfg = load_config(None)
        cfg.odometry.preprocessing.max_range = float(max_range)
        cfg.odometry.preprocessing.min_range = float(min_range)
        cfg.odometry.preprocessing.deskew = True
        cfg.odometry.mapping.voxel_size = float(voxel_size)
        cfg.odometry.registration.max_num_threads = int(max_num_threads)
        cfg.local_mapper.splitting_distance = float(splitting_distance)
        cfg.local_mapper.voxel_size = float(local_map_voxel)
        cfg.loop_closer.detector.density_map_resolution = float(local_map_voxel)
        cfg.loop_closer.overlap_threshold = float(overlap_threshold)
        cfg.occupancy_mapper.max_range = float(max_range)
        self._cfg = cfg
        self.spec: FrontendSpec | None = None
        self.slam = None
        self._pose = np.eye(4)
        self._node_stamps: list[float] = []

    def reset(self, spec: FrontendSpec) -> None:
        self.spec = spec
        with contextlib.redirect_stdout(io.StringIO()):  # the package prints every closure
            self.slam = _slam_class()(self._cfg)
        self.slam.closure_poses = []
        self._T_bl = np.asarray(spec.extrinsics["lidar"], dtype=float)  # base_link<-lidar
        self._T_bl_inv = np.linalg.inv(self._T_bl)
        self._pose = np.eye(4)
        self._node_stamps = []

    def update(self, obs: dict[str, Any], time: float) -> np.ndarray:
        if self.slam is None:
            raise RuntimeError("KissSlamFrontend.update() before reset(spec)")
        points, times, _ = self.spec.lidar_points(obs["lidar"])
        if len(points) == 0:  # the reset observation has no revolution yet
            return self._pose.copy()
        graph = self.slam.local_map_graph
        if not self._node_stamps:
            self._node_stamps.append(float(time))  # node 0: the first scan's pose
        nodes = graph.last_id
        with contextlib.redirect_stdout(io.StringIO()):
            self.slam.process_scan(points, times / self.spec.lidar_period)
        if graph.last_id != nodes:  # a new local map starts at this scan
            self._node_stamps.append(float(time))
        lidar = graph.last_keypose @ self.slam.odometry.last_pose
        self._pose = self._T_bl @ lidar @ self._T_bl_inv
        return self._pose.copy()

    def loop_closures(self) -> list[tuple[float, float, np.ndarray]]:
        """Accepted closures as (stamp_i, stamp_j, 4x4 base_link_i<-base_link_j)."""
        if self.slam is None:
            return []
        out = []
        for i, j, T_ij in self.slam.closure_poses:  # lidar_i<-lidar_j
            T = self._T_bl @ T_ij @ self._T_bl_inv
            out.append((self._node_stamps[i], self._node_stamps[j], T))
        return out

    def requires(self) -> frozenset[str]:
        return frozenset({"lidar"})

    def config(self) -> dict[str, Any]:
        out = {"name": self.name, "kiss_slam": self._cfg.model_dump()}
        out["kiss_slam"].pop("out_dir", None)  # the package's own CLI output folder, unused
        out["estimate"] = "latest local map's optimised key pose @ odometry since it (causal)"
        if self.spec is not None:
            out["extrinsic_base_link_lidar"] = self._T_bl.tolist()
        return out
