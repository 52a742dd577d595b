"""LiDAR odometry, LeGO-LOAM-style (seed section 3.3): the ``lidar`` front-end.

Per scan (``update``), with the stage modules of ``slamgym.evaluation.frontends.loam``:

1. ``projection``: the points into a 16 x 1800 range image in the scan frame (base_link's axes
   at the LiDAR origin);
2. ``ground`` and ``segmentation``: floor points of the lower rings; connected clusters of the
   rest, small ones dropped;
3. ``features``: sharp / less-sharp edges and flat / less-flat floor points per ring region;
4. ``deskew``: the sharp and flat points to the end of their revolution, once, with the
   initial guess of T at constant rate (``deskew``; ``lidar-inertial``: the gyro's rotation);
5. ``association`` + ``optimization``: the motion T = S(k-1) <- S(k) between the ends of two
   consecutive revolutions; flat floor points against the previous floor (plane residuals:
   roll, pitch, z), then sharp points against the previous edges (line residuals: x, y,
   yaw) and, with ``wall_planes`` (the default), wall points against the previous scan's
   walls (plane residuals, LOAM's planar points off the floor: LeGO-LOAM's two-step split
   gives the walls to neither step, and in a corridor the few far edges left y and yaw free),
   in ``rounds`` alternations, each re-associating with the current estimate. With
   fewer than ``MIN_MATCHES`` floor matches (no level floor in view, e.g. while pitching
   onto a ramp) the motion's roll, pitch and z are taken as zero (``lidar-inertial``: the
   gyro's roll and pitch). This scan's edge and planar maps, for the next scan, are deskewed
   with the final T; the planar map is thinned to the centroid of each 0.2 m cube and ring
   (LeGO-LOAM's voxel grid; ``features.voxel_centroids`` says why not one point per cube);
6. ``integration``: the chained pose, reported for base_link. The first scan only becomes the
   reference (the robot starts at rest); the estimate refers to the end of each revolution,
   which is the observation's ``time``.

The initial guess of T is the previous T (constant velocity).

Defaults are LeGO-LOAM's for the VLP-16 (7 ground ring pairs, 10 deg, 60 deg segmentation,
clusters >= 30 points, 6 regions, 2 / 20 / 4 features, 0.1 edge and flat thresholds, less-flat
points voxelised at 0.2 m, degeneracy threshold 10), except ``rounds``, the edge lines'
spread test (``edge_spread_m``: the forward bias's cause) and the wall planes
(``wall_planes``: the corridor); docs/frontends.md and docs/lego_loam.md have the measurements.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from slamgym.evaluation.frontends.base import Frontend, FrontendSpec
from slamgym.evaluation.frontends.loam import optimization as opt
from slamgym.evaluation.frontends.loam.association import RingCloud, match_edges, match_planes
from slamgym.evaluation.frontends.loam.deskew import constant_motion
from slamgym.evaluation.frontends.loam.features import Features, extract_features, voxel_centroids
from slamgym.evaluation.frontends.loam.ground import extract_ground
from slamgym.evaluation.frontends.loam.integration import PoseIntegrator
from slamgym.evaluation.frontends.loam.projection import RangeImage, project
from slamgym.evaluation.frontends.loam.segmentation import segment

MIN_MATCHES = 10  # fewer plane matches than this: roll, pitch, z are not estimated
LESS_FLAT_VOXEL_M = 0.2  # LeGO-LOAM's voxel grid leaf for the less-flat points, per ring
WALL_LEVEL = math.sin(math.radians(10.0))  # wall planes: normals within 10 deg of horizontal

# (xyz (N, 3), fraction (N,), T) -> xyz in the end-of-revolution frame
Deskew = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


def _transform(T: np.ndarray, p: np.ndarray) -> np.ndarray:
    return p @ T[:3, :3].T + T[:3, 3]


class LidarOdometry(Frontend):
    """LeGO-LOAM's odometry (no mapping) on the VLP-16's scans.

    Args (units): ``ground_ring_pairs``, ``ground_max_angle_deg``: ground extraction;
    ``segment_theta_deg``, ``min_cluster_points``: segmentation; ``regions``, ``n_sharp``,
    ``n_less_sharp``, ``n_flat``, ``edge_threshold``, ``flat_threshold`` (m^2): features;
    ``max_match_m``: largest distance to a previous feature; ``edge_spread_m``: largest
    scatter of an edge line's points off its axis (None: any; ``association.match_edges``);
    ``rounds``: plane-then-edge alternations; ``lm_iterations`` per step; ``huber_m``:
    residual scale of the robust weights; ``wall_planes``: wall points (``n_flat`` per region,
    off the floor) against the previous walls in the x, y, yaw step (False: LeGO-LOAM's
    edges only); ``degeneracy_threshold``: eigenvalue below which a
    direction is not updated (``loam.degeneracy``, LeGO-LOAM's 10); ``deskew``:
    constant-motion deskew on (off: every point as measured).

    Known limits: z drift from a small pitch bias
    in turns, and no roll/pitch estimate while no level floor is in view (``lidar-inertial``
    has the gyro there); figures in docs/frontends.md.
    """

    name = "lidar"

    def __init__(
        self,
        ground_ring_pairs: int = 7,
        ground_max_angle_deg: float = 10.0,
        segment_theta_deg: float = 60.0,
        min_cluster_points: int = 30,
        regions: int = 6,
        n_sharp: int = 2,
        n_less_sharp: int = 20,
        n_flat: int = 4,
        edge_threshold: float = 0.1,
        flat_threshold: float = 0.1,
        max_match_m: float = 1.0,
        edge_spread_m: float | None = 0.03,
        wall_planes: bool = True,
        rounds: int = 2,
        lm_iterations: int = 5,
        huber_m: float = 0.05,
        degeneracy_threshold: float = 10.0,
        deskew: bool = True,
    ) -> None:
        self.params = {
            "ground_ring_pairs": int(ground_ring_pairs),
            "ground_max_angle_deg": float(ground_max_angle_deg),
            "segment_theta_deg": float(segment_theta_deg),
            "min_cluster_points": int(min_cluster_points),
            "regions": int(regions),
            "n_sharp": int(n_sharp),
            "n_less_sharp": int(n_less_sharp),
            "n_flat": int(n_flat),
            "edge_threshold": float(edge_threshold),
            "flat_threshold": float(flat_threshold),
            "max_match_m": float(max_match_m),
            "edge_spread_m": None if edge_spread_m is None else float(edge_spread_m),
            "wall_planes": bool(wall_planes),
            "rounds": int(rounds),
            "lm_iterations": int(lm_iterations),
            "huber_m": float(huber_m),
            "degeneracy_threshold": float(degeneracy_threshold),
            "deskew": bool(deskew),
        }
        if self.params["rounds"] < 1 or self.params["lm_iterations"] < 1:
            raise ValueError(
                f"rounds and lm_iterations must be >= 1, got {rounds!r}, {lm_iterations!r}"
            )
        if not (self.params["max_match_m"] > 0 and self.params["huber_m"] > 0):
            raise ValueError(f"max_match_m and huber_m must be > 0 m, got {max_match_m}, {huber_m}")
        self.spec: FrontendSpec | None = None
        self._integrator: PoseIntegrator | None = None

    # ------------------------------------------------------------------ protocol
    def reset(self, spec: FrontendSpec) -> None:
        self.spec = spec
        T_bl = np.asarray(spec.extrinsics["lidar"], dtype=float)  # base_link <- lidar
        self._R_mount = T_bl[:3, :3]
        self._integrator = PoseIntegrator(T_bl[:3, 3])
        self._prev: tuple[RingCloud, RingCloud] | None = None
        self._motion = np.eye(4)  # last S(k-1) <- S(k)
        self.last_features: Features | None = None
        self.last_matches = (0, 0)  # (plane, edge) matches of the last registration
        self._outliers: np.ndarray | None = np.zeros((0, 3))
        self._outlier_input = None
        self.scans = 0  # scans processed since reset

    def update(self, obs: dict[str, Any], time: float) -> np.ndarray:
        if self._integrator is None:
            raise RuntimeError(f"{type(self).__name__}.update() before reset(spec)")
        spec = self.spec
        points, times, rings = spec.lidar_points(obs["lidar"])
        if len(points) == 0:  # the reset observation has no revolution yet
            return self._integrator.base_pose
        image = project(
            points,
            times,
            rings,
            spec.lidar_rings,
            spec.lidar_columns,
            spec.lidar_period,
            self._R_mount,
        )
        feats = self.features(image)
        guess, deskew = self._motion_model(obs)
        if self._prev is None:
            T = None
            final = guess
        else:
            T = self.register(image, feats, self._prev, guess, deskew)
            final = T
        self._prev = self._map(image, feats, final, deskew)
        self.scans += 1
        if T is None:
            return self._integrator.base_pose
        self._motion = T
        return self._integrator.add(T)

    def requires(self) -> frozenset[str]:
        return frozenset({"lidar"})

    def config(self) -> dict[str, Any]:
        out = {"name": self.name, **self.params}
        out["frame"] = "scan frame = base_link axes at the LiDAR origin; T per revolution end"
        if self.spec is not None:
            out["extrinsic_base_link_lidar"] = np.asarray(self.spec.extrinsics["lidar"]).tolist()
        return out

    @property
    def scan_pose(self) -> np.ndarray:
        """odom_S <- S: the last scan's pose in the scan frame's odom (``integration``)."""
        return self._integrator.pose.copy()

    def last_clouds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The last scan's less-sharp, less-flat and outlier points (N, 3), deskewed to its
        end, scan frame: what LeGO-LOAM's odometry hands its mapping."""
        edges, surfaces = self._prev
        return edges.points, surfaces.points, self.last_outliers

    @property
    def last_outliers(self) -> np.ndarray:
        """The last scan's outlier points (N, 3), deskewed to its end (computed on first use:
        only LeGO-LOAM's mapping reads them)."""
        if self._outliers is None:
            xyz, frac, deskew, T = self._outlier_input
            self._outliers = deskew(xyz, frac, T)
        return self._outliers

    # ------------------------------------------------------------------ stages
    def features(self, image: RangeImage) -> Features:
        """Ground, segmentation and feature extraction of one range image."""
        p = self.params
        ground = extract_ground(image, p["ground_ring_pairs"], p["ground_max_angle_deg"])
        seg = segment(image, ground, p["segment_theta_deg"], p["min_cluster_points"])
        feats = extract_features(
            image,
            ground,
            seg.keep,
            regions=p["regions"],
            n_sharp=p["n_sharp"],
            n_less_sharp=p["n_less_sharp"],
            n_flat=p["n_flat"],
            edge_threshold=p["edge_threshold"],
            flat_threshold=p["flat_threshold"],
            n_wall=p["n_flat"] if p["wall_planes"] else 0,
        )
        self.last_features = feats
        return feats

    def _motion_model(self, obs: dict[str, Any]) -> tuple[np.ndarray, Deskew]:
        """Initial guess of T and the deskew function; here constant velocity."""
        if self.params["deskew"]:
            return self._motion.copy(), constant_motion
        return self._motion.copy(), lambda xyz, fraction, T: xyz

    def _level_fallback(self, guess: np.ndarray) -> np.ndarray:
        """(roll, pitch, z) of the motion when the floor gives no constraint: none."""
        return np.zeros(3)

    @staticmethod
    def _points(image: RangeImage, idx: tuple[np.ndarray, np.ndarray]):
        rows, cols = idx
        # np.take of flat pixels: the same rows as image.xyz[rows, cols], several times faster
        flat = image.xyz.reshape(-1, 3)
        return np.take(flat, rows * image.shape[1] + cols, axis=0), image.fraction[cols], rows

    def _map(self, image, feats, T, deskew) -> tuple[RingCloud, RingCloud]:
        """This scan's edge and surface maps, deskewed with its final motion, for the next scan;
        ``last_outliers`` the same for the outlier cloud (LeGO-LOAM's mapping uses all three)."""
        e_xyz, e_frac, e_rows = self._points(image, feats.less_sharp)
        s_xyz, s_frac, s_rows = self._points(image, feats.less_flat)
        # one deskew call for both (the same T): the per-call set-up is paid once
        both = deskew(np.concatenate([e_xyz, s_xyz]), np.concatenate([e_frac, s_frac]), T)
        xyz, frac, _ = self._points(image, feats.outlier)
        self._outliers, self._outlier_input = None, (xyz, frac, deskew, T)
        surfaces = voxel_centroids(both[len(e_xyz) :], s_rows, LESS_FLAT_VOXEL_M)
        return RingCloud(both[: len(e_xyz)], e_rows), RingCloud(*surfaces)

    def register(
        self,
        image: RangeImage,
        feats: Features,
        prev: tuple[RingCloud, RingCloud],
        guess: np.ndarray,
        deskew: Deskew,
    ) -> np.ndarray:
        """The motion S(k-1) <- S(k) that puts this scan's features on the previous scan's."""
        p = self.params
        edges, planes = prev
        sharp_xyz, sharp_frac, _ = self._points(image, feats.sharp)
        flat_xyz, flat_frac, _ = self._points(image, feats.flat)
        # deskewed once, with the guess: re-deskewing with the estimate inside the iterations
        # (LOAM's TransformToStart) feeds the estimate's error back into its own inputs
        wall_xyz, wall_frac, _ = self._points(image, feats.wall)  # none without wall_planes
        both = deskew(
            np.concatenate([sharp_xyz, flat_xyz, wall_xyz]),
            np.concatenate([sharp_frac, flat_frac, wall_frac]),
            guess,
        )
        sp, fp, wp = np.split(both, [len(sharp_xyz), len(sharp_xyz) + len(flat_xyz)])
        up = self._integrator.pose[2, :3]  # odom's z in the previous scan frame (estimated)
        x = opt.from_matrix(guess)
        kw = {
            "iterations": p["lm_iterations"],
            "huber_m": p["huber_m"],
            "degenerate_eigenvalue": p["degeneracy_threshold"],
        }
        wp = wp if p["wall_planes"] else None
        for _ in range(p["rounds"]):
            T = opt.to_matrix(x)
            m = match_planes(planes, _transform(T, fp), p["max_match_m"])
            x = opt.solve_planes(x, fp[m.index], m.normal, m.d, **kw)
            x, n_edges = self._edge_step(x, sp, wp, prev, up, kw)
        self.last_matches = (len(m.index), n_edges)
        if len(m.index) < MIN_MATCHES:
            # no level floor in view (the robot pitching onto a ramp): the constant-velocity
            # guess would keep turning roll and pitch at the last rate, without bound
            x[[opt.ROLL, opt.PITCH, opt.TZ]] = self._level_fallback(guess)
            x, _ = self._edge_step(x, sp, wp, prev, up, kw)
        return opt.to_matrix(x)

    def _edge_step(self, x, sp, wp, prev, up, kw) -> tuple[np.ndarray, int]:
        """Step 2 (tx, ty, yaw) from the current estimate ``x``: the sharp points ``sp`` against
        the previous edges and, with ``wall_planes``, the wall points ``wp`` against the
        previous planar map's walls. Returns the new x and the number of edge matches."""
        p = self.params
        edges, planes = prev
        T = opt.to_matrix(x)
        e = match_edges(
            edges, _transform(T, sp), p["max_match_m"], up=up, max_spread=p["edge_spread_m"]
        )
        walls = None
        if wp is not None:
            w = match_planes(planes, _transform(T, wp), p["max_match_m"], 0.0, WALL_LEVEL)
            walls = (wp[w.index], w.normal, w.d)
        x = opt.solve_edges(x, sp[e.index], e.point, e.direction, walls=walls, **kw)
        return x, len(e.index)
