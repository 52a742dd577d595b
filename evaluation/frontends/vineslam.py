"""VineSLAM-style particle-filter SLAM (seed section 2.5; Aguiar et al.), our implementation.

Per scan (``update``), one stage per comment in :meth:`VineSlam.update`:

1. prior: the odometry front-end named by ``prior`` (``wheel``, ``lidar``, ``lidar-inertial``;
   the seed's contribution was swapping it) gives its pose; its motion since the last scan,
   ``delta`` = base_link(k-1)<-base_link(k), drives the filter. The wheel prior's rotation is
   VineSLAM's: roll and pitch from the gyro, yaw blended from the wheels' and the gyro's
   (``gyro``, :mod:`.vineslam_pf.innovation`), so a wheel slipping does not turn the filter;
2. deskew: every point moved into the LiDAR frame at the end of the revolution with that motion
   (the wheels') or with the filter's own motion over the last scan (the LiDAR priors');
3. features (base_link): corners and planars from the curvature along each ring (LeGO-LOAM's
   stages, :mod:`.vineslam_pf.features`), semiplanes by RANSAC with convex hulls
   (:mod:`.vineslam_pf.semiplanes`);
4. predict: each particle moves by ``delta`` plus noise growing with it
   (:mod:`.vineslam_pf.motion`) and, in the driving plane, with how far the last scan's
   weights moved the estimate off the prediction (``slip_gain``: when the wheels spin, the
   map pulls the estimate back every scan and the cloud widens to where the robot is); with
   a ``fallback`` odometry (the wheels, for the LiDAR priors) a share of the particles moves
   by the fallback's motion instead, so when the prior fails (a LiDAR odometry spinning or
   jumping where the hall gives it no hold) some particles are still where the robot is and
   the map's likelihood picks them (docs/vineslam.md);
5. weight: log-likelihood of the features against the voxel-grid map of features and of the
   semiplanes against the mapped semiplanes (:mod:`.vineslam_pf.likelihood`);
6. estimate: the weighted mean of the particles (or the best one), returned as odom<-base_link;
7. resample: systematic, when the effective sample size falls below ``resample_ess`` x N;
8. map: the scan's features and semiplanes inserted at the estimate, semiplanes merged.

Frames: the map frame is odom (base_link at the start). The estimate is the filter's, so unlike
the prior it can correct z, roll and pitch (floor, ramps) and the prior's drift as long as the
map holds; there is no loop closure (the seed: "drift is not corrected over time").
"""

from __future__ import annotations

import time as _time
from typing import Any

import numpy as np

from slamgym.evaluation.frontends.base import (
    Frontend,
    FrontendSpec,
    imu_sample_period,
    imu_samples,
)
from slamgym.evaluation.frontends.vineslam_pf.features import (
    FeatureConfig,
    extract_features,
    voxel_first,
)
from slamgym.evaluation.frontends.vineslam_pf.innovation import (
    gyro_rotation,
    wheel_gyro_increment,
)
from slamgym.evaluation.frontends.vineslam_pf.likelihood import (
    associate,
    point_log_likelihood,
    semiplane_log_likelihood,
)
from slamgym.evaluation.frontends.vineslam_pf.motion import MotionNoise, deskew, propagate
from slamgym.evaluation.frontends.vineslam_pf.particles import ParticleSet
from slamgym.evaluation.frontends.vineslam_pf.resampling import (
    effective_sample_size,
    systematic_resample,
)
from slamgym.evaluation.frontends.vineslam_pf.semiplanes import SemiplaneMap, fit_semiplanes
from slamgym.evaluation.frontends.vineslam_pf.voxel_map import FeatureVoxelMap

PRIORS = ("wheel", "lidar", "lidar-inertial")
# The wheels say nothing of z, roll and pitch (the gyro gives the increment's roll and pitch),
# so the filter explores them only as far as the floor and ramps need (30 % of the in-plane
# noise; at full scale pitch wandered, docs/frontends.md; 10 % or 100 % left the uneven floor's
# error as it was, docs/vineslam.md). The LiDAR priors are 6-DoF.
DEFAULT_NOISE = {
    "wheel": MotionNoise(off_plane_scale=0.3),
    "lidar": MotionNoise(),
    "lidar-inertial": MotionNoise(),
}


def make_prior(name: str) -> Frontend:
    """The odometry front-end used as motion prior, by registry name."""
    from slamgym.evaluation.frontends import FRONTENDS

    if name not in PRIORS:
        raise ValueError(f"vineslam prior must be one of {', '.join(PRIORS)}; got {name!r}")
    if name not in FRONTENDS:
        raise ValueError(
            f"vineslam prior {name!r} is not available: no front-end {name!r} is registered "
            f"(registered: {', '.join(sorted(FRONTENDS))})"
        )
    return FRONTENDS[name]()


class VineSlam(Frontend):
    """Particle-filter SLAM on point features and semiplanes.

    Args:
        prior: odometry front-end for the prediction step (``wheel``, ``lidar``,
            ``lidar-inertial``; must be registered).
        particles: particle count N.
        noise: motion noise (:class:`~.vineslam_pf.motion.MotionNoise`); default per prior
            (``DEFAULT_NOISE``).
        sigma_point: std (m) of the feature-to-map distance; ``n_eff_corners`` /
            ``n_eff_planars``: how many independent measurements a scan's features count as.
        sigma_angle (rad) / sigma_plane (m): semiplane normal and plane-distance std.
        resample_ess: resample when ESS < resample_ess * N.
        estimate: ``"mean"`` (weighted mean) or ``"best"`` (highest weight); the map is
            updated at the same pose.
        voxel: feature-map voxel (m); ``truncation`` (m) distance cap of the lookup.
        plane_voxel (m), plane_range (m): the cloud the semiplanes are fitted to.
        fallback: a second odometry (``wheel`` or None) proposing the motion of a
            ``fallback_share`` of the particles each scan; default ``wheel`` for the LiDAR
            priors, None for the wheel prior.
        deskew_with: the motion the scan is deskewed with: ``prior`` (this revolution's, as the
            prior measured it) or ``estimate`` (the filter's over the last scan, constant
            velocity); default ``prior`` for the wheels, ``estimate`` for the LiDAR priors,
            whose failures (a spin of 10 deg per scan) would otherwise distort the scan itself.
        gyro: the wheel prior's increment takes its roll, pitch and (blended) yaw from the
            gyro, as VineSLAM's does (:mod:`.vineslam_pf.innovation`); default True for the
            wheel prior. The LiDAR priors measure their own rotation (must be False).
        slip_gain: the proposal's std along body x and y grows by ``slip_gain`` x the distance
            (m, in that plane) the last scan's weights moved the estimate off the predicted
            cloud's centre: the map's evidence that the prior's increment is wrong, as when
            the wheels spin (docs/vineslam.md, Ramp30); default 1 for the wheel prior, 0 (off,
            not measured) for the LiDAR priors.
        seed: the filter's random generator (noise, RANSAC, resampling).
    """

    name = "vineslam"

    def __init__(
        self,
        prior: str = "wheel",
        particles: int = 100,
        noise: MotionNoise | None = None,
        sigma_point: float = 0.08,
        n_eff_corners: float = 5.0,
        n_eff_planars: float = 20.0,
        sigma_angle: float = 0.005,
        sigma_plane: float = 0.02,
        resample_ess: float = 0.5,
        estimate: str = "mean",
        voxel: float = 0.3,
        truncation: float = 0.3,
        plane_voxel: float = 0.3,
        plane_range: float = 25.0,
        features: FeatureConfig | None = None,
        fallback: str | None = "default",
        fallback_share: float = 0.2,
        deskew_with: str = "default",
        gyro: bool | str = "default",
        slip_gain: float | str = "default",
        seed: int = 0,
    ) -> None:
        if prior not in PRIORS:
            raise ValueError(f"vineslam prior must be one of {', '.join(PRIORS)}; got {prior!r}")
        if not isinstance(particles, int) or particles < 1:
            raise ValueError(f"particles must be an integer >= 1, got {particles!r}")
        if estimate not in ("mean", "best"):
            raise ValueError(f"estimate must be 'mean' or 'best', got {estimate!r}")
        if fallback == "default":
            fallback = None if prior == "wheel" else "wheel"
        if fallback not in (None, "wheel"):
            raise ValueError(f"vineslam fallback must be 'wheel' or None, got {fallback!r}")
        if not 0.0 <= fallback_share < 1.0:
            raise ValueError(f"fallback_share must be in [0, 1), got {fallback_share!r}")
        if not 0.0 <= resample_ess <= 1.0:
            raise ValueError(f"resample_ess must be in [0, 1], got {resample_ess!r}")
        for key, value in (
            ("sigma_point", sigma_point),
            ("sigma_angle", sigma_angle),
            ("sigma_plane", sigma_plane),
            ("plane_voxel", plane_voxel),
            ("plane_range", plane_range),
        ):
            if not value > 0:
                raise ValueError(f"{key} must be > 0, got {value!r}")
        self.prior_name = prior
        self.n = particles
        self.noise = noise if noise is not None else DEFAULT_NOISE[prior]
        self.sigma_point, self.n_eff = float(sigma_point), (n_eff_corners, n_eff_planars)
        self.sigma_angle, self.sigma_plane = float(sigma_angle), float(sigma_plane)
        self.resample_ess, self.estimate = float(resample_ess), estimate
        self.voxel, self.truncation = float(voxel), float(truncation)
        self.plane_voxel, self.plane_range = float(plane_voxel), float(plane_range)
        self.feature_cfg = features if features is not None else FeatureConfig()
        self.seed = seed
        if gyro == "default":
            gyro = prior == "wheel"
        if gyro not in (True, False):
            raise ValueError(f"gyro must be True or False, got {gyro!r}")
        if gyro and prior != "wheel":
            raise ValueError(f"gyro applies to the wheel prior only, not to prior {prior!r}")
        self.gyro = bool(gyro)
        if slip_gain == "default":
            # 1: the next increment may be as wrong as the last one was (a slip lasts many
            # scans: 0.6 s starting on the uneven floor, ~15 s on Ramp30's slope), so one
            # standard deviation of the proposal covers the error the map just showed
            slip_gain = 1.0 if prior == "wheel" else 0.0
        if not (isinstance(slip_gain, (int, float)) and 0 <= slip_gain < float("inf")):
            raise ValueError(f"slip_gain must be a finite number >= 0, got {slip_gain!r}")
        self.slip_gain = float(slip_gain)
        self.prior = make_prior(prior)  # fails now, with a clear message, if it is missing
        self.fallback_name, self.fallback_share = fallback, float(fallback_share)
        if deskew_with == "default":
            deskew_with = "prior" if prior == "wheel" else "estimate"
        if deskew_with not in ("prior", "estimate"):
            raise ValueError(f"deskew_with must be 'prior' or 'estimate', got {deskew_with!r}")
        self.deskew_with = deskew_with
        self.fallback = None if fallback is None else make_prior(fallback)
        self.spec: FrontendSpec | None = None
        self.timing: dict[str, float] = {}

    def reset(self, spec: FrontendSpec) -> None:
        self.spec = spec
        self.prior.reset(spec)
        if self.fallback is not None:
            self.fallback.reset(spec)
        self._fallback_pose: np.ndarray | None = None
        self.fallback_wins = 0  # scans whose best particle moved by the fallback
        self.rng = np.random.default_rng(self.seed)
        self._T_bl = np.asarray(spec.extrinsics["lidar"], dtype=float)  # base_link<-lidar
        self._T_bl_inv = np.linalg.inv(self._T_bl)
        self._T_bi = np.asarray(spec.extrinsics["imu"], dtype=float) if self.gyro else None
        self.particles = ParticleSet.around(np.eye(4), self.n)
        self.corners = FeatureVoxelMap("line", self.voxel, self.truncation)
        self.planars = FeatureVoxelMap("plane", self.voxel, self.truncation)
        self.semiplanes = SemiplaneMap()
        self._prior_pose: np.ndarray | None = None
        self._pose = np.eye(4)
        self._motion = np.eye(4)  # the estimate's motion over the last scan
        self.slip = 0.0  # m: how far the last scan's weights moved the estimate (0: slip_gain 0)
        self.resamples = 0
        self.timing = {}

    def _tick(self, stage: str, t0: float) -> float:
        t1 = _time.perf_counter()
        self.timing[stage] = self.timing.get(stage, 0.0) + (t1 - t0)
        return t1

    def update(self, obs: dict[str, Any], time: float) -> np.ndarray:
        if self.spec is None:
            raise RuntimeError("VineSlam.update() before reset(spec)")
        t0 = _time.perf_counter()
        # 1. prior: its motion since the last scan
        delta = self.prior_increment(obs, time)
        fb_delta = None
        if self.fallback is not None:
            fb_pose = np.asarray(self.fallback.update(obs, time), dtype=float)
            if self._fallback_pose is None:
                self._fallback_pose = fb_pose
            fb_delta = np.linalg.inv(self._fallback_pose) @ fb_pose
            self._fallback_pose = fb_pose
        t0 = self._tick("prior", t0)
        points, times, rings = self.spec.lidar_points(obs["lidar"])
        if len(points) == 0:  # the reset observation has no revolution yet
            propagate(self.particles, delta, MotionNoise(0, 0, 0, 0, 0, 0), self.rng)
            self._pose = self.particles.mean()
            return self._pose.copy()
        # 2. deskew into the LiDAR frame at the end of the revolution
        period = self.spec.lidar_period
        motion = delta if self.deskew_with == "prior" else self._motion
        delta_lidar = self._T_bl_inv @ motion @ self._T_bl
        points = deskew(points, np.clip(times / period, 0.0, 1.0), delta_lidar)
        t0 = self._tick("deskew", t0)
        # 3. features (base_link): corners, planars, semiplanes
        sp = self.spec
        corners, planars = extract_features(
            points,
            times,
            rings,
            sp.lidar_rings,
            sp.lidar_columns,
            period,
            self.feature_cfg,
            self.rng,
        )
        Rb, tb = self._T_bl[:3, :3], self._T_bl[:3, 3]
        corners, planars = corners @ Rb.T + tb, planars @ Rb.T + tb
        t0 = self._tick("features", t0)
        x, y, z = points[:, 0], points[:, 1], points[:, 2]  # the norm by columns: 3x faster
        close = np.sqrt(x * x + y * y + z * z) < self.plane_range
        near, near_rings = points[close] @ Rb.T + tb, rings[close]
        keep = voxel_first(near, self.plane_voxel)
        planes = fit_semiplanes(near[keep], self.rng, rings=near_rings[keep])
        t0 = self._tick("semiplanes", t0)
        # 4. predict; the fallback's share drawn anew each scan
        fb = np.zeros(self.n, bool)
        if fb_delta is not None and self.fallback_share > 0:
            fb = self.rng.random(self.n) < self.fallback_share
            propagate(self.particles, fb_delta, DEFAULT_NOISE[self.fallback_name], self.rng, fb)
        propagate(self.particles, delta, self.noise, self.rng, ~fb, self.slip_gain * self.slip)
        t0 = self._tick("predict", t0)
        # 5. weight
        if self.slip_gain > 0:  # the cloud's centre before the weights (slip evidence)
            predicted = self.particles.weights @ self.particles.t
        if len(self.corners) + len(self.planars) > 0:
            p = self.particles
            ref = p.mean()
            ll = point_log_likelihood(
                p.R, p.t, corners, self.corners, self.sigma_point, self.n_eff[0]
            )
            ll += point_log_likelihood(
                p.R, p.t, planars, self.planars, self.sigma_point, self.n_eff[1]
            )
            pairs = associate(planes, self.semiplanes, ref[:3, :3], ref[:3, 3])
            ll += semiplane_log_likelihood(p.R, p.t, pairs, self.sigma_angle, self.sigma_plane)
            p.log_w = p.log_w + ll
            p.log_w -= p.log_w.max()
        t0 = self._tick("weight", t0)
        # 6. estimate
        self.fallback_wins += bool(fb[int(np.argmax(self.particles.log_w))])
        pose = self.particles.mean() if self.estimate == "mean" else self.particles.best()
        # 7. resample
        if effective_sample_size(self.particles.weights) < self.resample_ess * self.n:
            idx = systematic_resample(self.particles.weights, self.rng)
            self.particles = self.particles.select(idx)
            self.resamples += 1
        t0 = self._tick("estimate+resample", t0)
        # 8. map at the estimate
        R, t = pose[:3, :3], pose[:3, 3]
        self.corners.insert(corners @ R.T + t)
        self.planars.insert(planars @ R.T + t)
        for s in planes:
            self.semiplanes.add(s.transformed(R, t))
        self._tick("map", t0)
        self._motion = np.linalg.inv(self._pose) @ pose
        self._pose = pose
        # how far this scan's weights moved the estimate off the prediction in the driving
        # plane (body x, y): the map's evidence that the wheels' increment was wrong (0 while
        # the map is empty)
        if self.slip_gain > 0:
            self.slip = float(np.linalg.norm((R.T @ (t - predicted))[:2]))
        return pose.copy()

    def prior_increment(self, obs: dict[str, Any], time: float) -> np.ndarray:
        """The prior's motion base_link(k-1)<-base_link(k) since the last call (identity on the
        first), with the gyro's rotation when ``gyro`` is on: what the particles move by
        (stage 1 of :meth:`update`, which calls it; ``benchmarks/prior_increments.py`` too)."""
        prior_pose = np.asarray(self.prior.update(obs, time), dtype=float)
        first = self._prior_pose is None
        if first:
            self._prior_pose = prior_pose
        delta = np.linalg.inv(self._prior_pose) @ prior_pose
        self._prior_pose = prior_pose
        gyro = self._gyro_rotation(obs) if self.gyro and not first else None
        if gyro is not None:  # else the wheels' rotation, for a revolution without samples
            delta = wheel_gyro_increment(delta, gyro)
        return delta

    def _gyro_rotation(self, obs: dict[str, Any]) -> np.ndarray | None:
        """The gyro's rotation (base_link) over this observation's IMU samples; None when the
        revolution has none (a recording's slower IMU may leave one without a sample)."""
        msg = "vineslam's gyro option needs obs['imu'] ((K, 10) gyro, ...)"
        imu = imu_samples(obs, msg, allow_empty=True)
        if not len(imu):
            return None
        R_bi = self._T_bi[:3, :3]  # base_link <- imu
        return gyro_rotation(imu[:, :3] @ R_bi.T, imu_sample_period(self.spec, len(imu)))

    def requires(self) -> frozenset[str]:
        out = {"lidar", *self.prior.requires()}
        if self.gyro:
            out.add("imu")
        if self.fallback is not None:
            out |= self.fallback.requires()
        return frozenset(out)

    def config(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "prior": self.prior_name,
            "prior_config": self.prior.config(),
            "fallback": self.fallback_name,
            "fallback_share": self.fallback_share,
            "deskew_with": self.deskew_with,
            "gyro": self.gyro,
            "slip_gain": self.slip_gain,
            "particles": self.n,
            "noise": dict(self.noise.__dict__),
            "sigma_point": self.sigma_point,
            "n_eff_corners": self.n_eff[0],
            "n_eff_planars": self.n_eff[1],
            "sigma_angle": self.sigma_angle,
            "sigma_plane": self.sigma_plane,
            "resample_ess": self.resample_ess,
            "estimate": self.estimate,
            "voxel": self.voxel,
            "truncation": self.truncation,
            "plane_voxel": self.plane_voxel,
            "plane_range": self.plane_range,
            "features": dict(self.feature_cfg.__dict__),
            "seed": self.seed,
        }
