"""slamgym-pgo: pose-graph SLAM with loop closure over any odometry front-end.

Per observation (:meth:`SlamgymPgo.update`):

1. odometry: the odometry front-end (``kiss-icp`` by default, with the encoders' and gyro's
   motion guess and the floor cropped, ``DEFAULT_ODOMETRY_OPTIONS``) gives odom<-base_link;
2. vertical: its step's rise is rebuilt from its rotation (:class:`.pgo.vertical.GroundMotion`);
3. scan: deskewed with the odometry's motion, buffered for the submaps, its floor planes fitted
   (:class:`.pgo.vertical.FloorLevels`). A sparse scan (most rays blocked) is left out, and no
   keyframe is made until it has left the buffer (the odometry can jump across it);
4. keyframe, every ``keyframe_distance`` m / ``keyframe_angle_deg`` of odometry or wheel
   motion: a :class:`.pgo.graph.PoseGraph` node with the odometry's relative pose, a wheel
   factor where the submap leaves a horizontal direction unconstrained (``wheel``), the IMU's
   roll and pitch (:class:`.pgo.vertical.Attitude`) and the floor levels it sees;
5. loop closure for it (:class:`.pgo.loop_closure.LoopCloser`): candidates near it in the
   graph, Scan Context, ICP and its tests, and a second closure to confirm a large correction;
6. output (causal): the latest keyframe's optimised pose composed with the odometry since it,
   on the floor level under it (``floor_output``). Past outputs are not revised;
   :meth:`SlamgymPgo.keyframe_poses` has the optimised ones.

Parameters: :class:`~.pgo.config.PgoConfig` (default, unit and range of each), as keyword
arguments or ``config=``. Design notes and the measurements behind the defaults are in
docs/slamgym_pgo.md.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import replace
from typing import Any

import numpy as np

from slamgym.evaluation.frontends.base import Frontend, FrontendSpec
from slamgym.evaluation.frontends.pgo.config import PgoConfig
from slamgym.evaluation.frontends.pgo.graph import PoseGraph
from slamgym.evaluation.frontends.pgo.keyframes import (
    Keyframe,
    KeyframePolicy,
    SubmapBuffer,
    deskew,
    moved,
    weak_direction,
)
from slamgym.evaluation.frontends.pgo.loop_closure import LOOP_STATS, LoopCloser
from slamgym.evaluation.frontends.pgo.scan_context import ScanContext
from slamgym.evaluation.frontends.pgo.verification import cloud
from slamgym.evaluation.frontends.pgo.vertical import UP, Attitude, FloorLevels, GroundMotion

# kiss-icp under the graph: without the floor's rings, which hold it still when it starts from
# rest; the encoders' and gyro's guess carries it instead, and the vertical factors hold z
DEFAULT_ODOMETRY_OPTIONS = {"kiss-icp": {"prediction": "wheel-imu", "crop_below": 0.15}}
STATS = ("keyframes", *LOOP_STATS, "wheel", "attitude", "floor", "sparse")

__all__ = ["DEFAULT_ODOMETRY_OPTIONS", "PgoConfig", "SlamgymPgo"]


class SlamgymPgo(Frontend):
    """Pose-graph SLAM over an odometry front-end (see the module docstring).

    ``odometry``: a registry name or a :class:`Frontend`; ``odometry_options``: the named
    front-end's keyword arguments (default: its ``DEFAULT_ODOMETRY_OPTIONS``, else none).
    ``config``: a :class:`PgoConfig`; keyword ``params`` set its fields (over ``config``'s).
    ``name``: the name its ``config()`` gives (a system built on it, e.g. ``vineslam-pgo``).
    ``stats`` counts keyframes, loop-closure outcomes and factors since the last reset.
    """

    name = "slamgym-pgo"

    def __init__(
        self,
        odometry: str | Frontend = "kiss-icp",
        odometry_options: dict[str, Any] | None = None,
        *,
        config: PgoConfig | None = None,
        name: str | None = None,
        **params: Any,
    ) -> None:
        if name is not None:
            if not isinstance(name, str) or not name:
                raise TypeError(f"name = {name!r}; expected a non-empty string")
            self.name = name
        if config is None:
            config = PgoConfig(**params)
        elif isinstance(config, PgoConfig):
            config = replace(config, **params)
        else:
            raise TypeError(f"config = {config!r}; expected a PgoConfig or None")
        self.cfg = config
        if isinstance(odometry, str):
            from slamgym.evaluation.frontends import make_frontend

            if odometry_options is None:
                odometry_options = DEFAULT_ODOMETRY_OPTIONS.get(odometry, {})
            self.odometry_name = odometry
            self.odometry = make_frontend(odometry, **odometry_options)
        elif odometry_options:
            raise ValueError("odometry_options need a front-end name, not a Frontend instance")
        elif isinstance(odometry, Frontend):
            self.odometry_name = getattr(odometry, "name", type(odometry).__name__)
            self.odometry = odometry
        else:
            raise TypeError(f"odometry = {odometry!r}; expected a front-end name or a Frontend")
        self.policy = KeyframePolicy(
            config.keyframe_distance, math.radians(config.keyframe_angle_deg)
        )
        self.scan_context = ScanContext()
        self.wheel = None
        if config.wheel != "off":
            from slamgym.evaluation.frontends.wheel import WheelOdometry

            self.wheel = WheelOdometry()
        self.spec: FrontendSpec | None = None
        self._pose = np.eye(4)
        self.stats: dict[str, int] = {}

    # --- the Frontend protocol -----------------------------------------------------------
    def reset(self, spec: FrontendSpec) -> None:
        cfg = self.cfg
        self.spec = spec
        self.odometry.reset(spec)
        if self.wheel is not None:
            self.wheel.reset(spec)
        self._wheel_pose = np.eye(4)
        self._T_bl = np.asarray(spec.extrinsics["lidar"], dtype=float)  # base_link<-lidar
        self.graph = PoseGraph(relinearize_threshold=self.cfg.relinearize_threshold)
        self.stats = dict.fromkeys(STATS, 0)
        self.attitude: Attitude | None = None
        if cfg.attitude == "imu":
            if "imu" not in spec.extrinsics:
                raise KeyError("slamgym-pgo with attitude='imu' needs the IMU's extrinsic")
            R_bi = np.asarray(spec.extrinsics["imu"], dtype=float)[:3, :3]  # base<-imu
            self.attitude = Attitude(cfg, self.graph, R_bi)
        self.ground = GroundMotion(cfg)
        self.floor = FloorLevels(cfg, self.graph)
        self.loops = LoopCloser(cfg, self.graph, self.scan_context, self.stats)
        self.buffer = SubmapBuffer(cfg.submap_scans, cfg.submap_voxel, cfg.submap_range)
        self.keyframes: list[Keyframe] = []
        self._prev_odom: np.ndarray | None = None
        self._path = 0.0
        self._counts: deque = deque(maxlen=50)  # recent scans' point counts
        self._scans = 0  # scans with points so far
        self._sparse_until = 0  # no keyframe before this scan (a sparse one is in the buffer)
        self._sparse_since_keyframe = False
        self._pose = np.eye(4)

    def update(self, obs: dict[str, Any], time: float) -> np.ndarray:
        if self.spec is None:
            raise RuntimeError("SlamgymPgo.update() before reset(spec)")
        cfg = self.cfg
        odom = np.asarray(self.odometry.update(obs, time), dtype=float)
        if self.attitude is not None:
            self.attitude.read(obs)
        if self.wheel is not None:
            self._wheel_pose = self.wheel.update(obs, time)
        points, times, _ = self.spec.lidar_points(obs["lidar"])
        if len(points) == 0 and not self._counts:  # the reset observation has no revolution yet
            self._prev_odom = odom
            self.ground.start(odom, time)
            return self._output(odom)
        prev = self._prev_odom if self._prev_odom is not None else odom
        self.ground.advance(prev, odom, time)
        self._path += moved(prev, odom)[0]
        self._scans += 1
        if self._counts and len(points) < cfg.min_scan_fraction * np.median(self._counts):
            # most rays blocked (a person at the sensor): the odometry can jump for a scan or
            # two, so no keyframe until this scan has left the submap
            self._sparse_until = self._scans + cfg.submap_scans
            self._sparse_since_keyframe = True
            self.stats["sparse"] += 1
            self.floor.scan(None)
        else:
            base = points @ self._T_bl[:3, :3].T + self._T_bl[:3, 3]
            fraction = np.clip(times / self.spec.lidar_period, 0.0, 1.0)
            scan = deskew(base, fraction, np.linalg.inv(prev) @ odom)
            self.buffer.add(scan, odom)
            self.floor.scan(scan)
        self._counts.append(len(points))
        self._prev_odom = odom
        if not self.keyframes:
            self._add_keyframe(odom, time)
        elif self._scans < self._sparse_until:
            pass  # wait until the sparse scan has left the submap and the odometry settled
        elif self.policy.due(self.keyframes[-1].odom, odom) or (
            self.wheel is not None
            and self.policy.due(self.keyframes[-1].extra["wheel"], self._wheel_pose)
        ):
            self._add_keyframe(odom, time)
            self.loops.close(self.keyframes)
        return self._output(odom)

    def requires(self) -> frozenset[str]:
        out = set(self.odometry.requires()) | {"lidar"}
        if self.wheel is not None:
            out.add("wheels")
        if self.cfg.attitude == "imu":
            out.add("imu")
        return frozenset(out)

    def config(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "odometry": self.odometry_name,
            "odometry_config": self.odometry.config(),
            **self.cfg.dump(),
            "scan_context": {
                "num_rings": self.scan_context.num_rings,
                "num_sectors": self.scan_context.num_sectors,
                "max_radius": self.scan_context.max_radius,
            },
            "estimate": "latest keyframe's optimised pose @ odometry since it (causal)",
        }

    # --- results -------------------------------------------------------------------------
    def loop_closures(self) -> list[tuple[float, float, np.ndarray]]:
        """Accepted closures as (stamp_i, stamp_j, 4x4 base_link_i<-base_link_j)."""
        return [
            (self.keyframes[c].stamp, self.keyframes[k].stamp, T.copy())
            for c, k, T in self.loops.closures
        ]

    def keyframe_poses(self) -> tuple[np.ndarray, np.ndarray]:
        """(stamps, optimised odom<-base_link poses) of every keyframe, as of now."""
        return np.array([kf.stamp for kf in self.keyframes]), self.graph.poses()

    # --- internals -----------------------------------------------------------------------
    def _up(self) -> np.ndarray:
        """ "Up" in the odom frame: the IMU's at keyframe 0, else base_link's z there."""
        up = self.attitude.up_odom if self.attitude is not None else None
        return UP if up is None else up

    def _output(self, odom: np.ndarray) -> np.ndarray:
        if self.keyframes:
            kf = self.keyframes[-1]
            self._pose = (
                self.graph.pose(kf.id) @ np.linalg.inv(kf.extra["ground"]) @ self.ground.pose
            )
            if self.cfg.floor_output:
                self._pose = self.floor.on_floor(self._pose, self._up())
        else:
            self._pose = odom
        return self._pose.copy()

    def _add_keyframe(self, odom: np.ndarray, time: float) -> None:
        points = self.buffer.submap(odom)
        k = len(self.keyframes)
        pcd = cloud(points) if len(points) >= 10 else None
        ratio, weak = weak_direction(np.asarray(pcd.normals)) if pcd is not None else (0.0, None)
        if k == 0:
            self.graph.add_first(odom)
        else:
            self._link(odom, ratio, weak)
        if self.attitude is not None and self.attitude.add(k):
            self.stats["attitude"] += 1
        self.stats["floor"] += self.floor.observe(k, self._up())
        kf = Keyframe(k, float(time), odom.copy(), points, self._path)
        kf.extra.update(wheel=self._wheel_pose.copy(), ratio=ratio, ground=self.ground.pose.copy())
        self.keyframes.append(kf)
        self.loops.add(k, points, pcd)
        self.stats["keyframes"] += 1

    def _link(self, odom: np.ndarray, ratio: float, weak: np.ndarray | None) -> None:
        """The new node after the last keyframe: the (ground-motion) odometry's relative pose,
        less trusted along a weak direction ``weak`` (submap ratio ``ratio``), and a wheel
        factor when ``wheel`` asks for one or a sparse scan was crossed."""
        p, last = self.cfg, self.keyframes[-1]
        step = moved(last.odom, odom)[0]
        st = p.odom_sigma_t0 + p.odom_sigma_t_per_m * step
        sr = p.odom_sigma_r0 + p.odom_sigma_r_per_m * step
        info = np.diag([sr**-2] * 3 + [st**-2] * 3)
        relative = np.linalg.inv(last.extra["ground"]) @ self.ground.pose
        if p.ground:
            sz = p.ground_sigma_z0 + p.ground_sigma_z_per_m * step
            info[5, 5] = sz**-2
        extra = []
        w = min(1.0, ratio / p.degenerate_ratio)
        if w < 1.0 and weak is not None:
            # scan matching can slide along ``weak``: trust it less there (down to 1 %)
            info[3:, 3:] -= (1.0 - max(w, 0.01)) * st**-2 * np.outer(weak, weak)
        sparse, self._sparse_since_keyframe = self._sparse_since_keyframe, False
        if self.wheel is not None and (p.wheel == "always" or w < 1.0 or sparse):
            rel = np.linalg.inv(last.extra["wheel"]) @ self._wheel_pose
            sw = p.wheel_sigma_t0 + p.wheel_sigma_t_per_m * moved(np.eye(4), rel)[0]
            sig = [1.0, 1.0, p.wheel_sigma_yaw, sw, sw, 1.0]  # planar: no z/roll/pitch
            extra.append((len(self.keyframes) - 1, rel, sig, True))
            self.stats["wheel"] += 1
        self.graph.add_next(relative, info, extra)
