"""The spinning Velodyne VLP-16: 16 rings x 1800 columns per 0.1 s revolution, motion distorted.

Geometry (sensor frame: x forward, y left, z up, origin at the ``lidar`` site):

* ring r (row r of a scan) has elevation ``config.elevations_deg[r]``, ascending:
  -15 deg ... +15 deg in 2 deg steps;
* column c (column c of a scan) fires at ``column_times[c] = c * period / columns`` seconds after
  the scan starts, at azimuth ``azimuths[c] = pi - 2 pi c / columns`` wrapped to (-pi, pi]
  (radians, counter-clockwise from +x). The scan starts at the rear (azimuth pi) and the head
  spins clockwise seen from above, as a real VLP-16 does: rear (c = 0), left (c = 450),
  front (c = 900), right (c = 1350);
* a ray's unit direction is ``(cos el cos az, cos el sin az, sin el)``.

Per revolution the env calls :meth:`Vlp16.begin_scan`, then after every physics substep k
:meth:`Vlp16.cast_dynamic` (records where the moving geoms are while the columns of substep k
fire), then :meth:`Vlp16.end_scan` with the S + 1 base poses of the revolution. That casts every
static ray in one Embree call, and the columns whose rays can reach a moving geom (bounding-sphere
culling) with ``mj_multiRay`` against the geoms as recorded for their substep. Each column is
cast from the pose the sensor has at its firing time (position interpolated linearly between
substep poses, rotation along the geodesic), and its points are expressed in the sensor frame of
that same time, so a moving robot gets motion-distorted scans, as a real one does.

Ranges are in metres, float32 (rings, columns); 0.0 means no return (nothing hit, or the noisy
range fell outside [min_range, max_range]).
"""

from __future__ import annotations

import mujoco
import numpy as np

from slamgym.constants import (
    BASE_BODY,
    LIDAR_SITE,
)
from slamgym.sensors.dynamic_caster import DynamicCaster
from slamgym.sensors.lidar_config import LidarConfig, is_int
from slamgym.sensors.lidar_points import check_ranges, ranges_to_points, synthetic_intensity
from slamgym.sensors.lidar_unit import LidarUnit
from slamgym.sensors.raycast import StaticScene
from slamgym.transforms import PoseSegments, interpolate_poses

__all__ = ["LidarConfig", "Vlp16", "interpolate_poses", "lidar_extrinsic"]

# Moving geoms farther than max_range + this are not cast (such a hit could not come back into
# range with any plausible noise).
_DYNAMIC_CUTOFF_MARGIN = 1.0


def lidar_extrinsic(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """base_link<-lidar (4,4) from the ``lidar`` site and ``base_link`` body in ``data``.

    ``data`` must hold the kinematics (``mj_forward``).
    """
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, LIDAR_SITE)
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, BASE_BODY)
    if site < 0 or body < 0:
        raise ValueError(
            f"the model has no site {LIDAR_SITE!r} or body {BASE_BODY!r}; pass the LiDAR "
            "extrinsic (4x4 base_link<-lidar) explicitly"
        )
    Rb = data.xmat[body].reshape(3, 3)
    Rs = data.site_xmat[site].reshape(3, 3)
    T = np.eye(4)
    T[:3, :3] = Rb.T @ Rs
    T[:3, 3] = Rb.T @ (data.site_xpos[site] - data.xpos[body])
    return T


class Vlp16:
    """A spinning VLP-16 on the robot: static world by Embree, moving geoms by MuJoCo.

    Args:
        model, data: the MuJoCo model and a data whose kinematics are current (``mj_forward``);
            the static scene (geom group 0) is triangulated from it once, here.
        config: the :class:`LidarConfig` (default: a VLP-16 with 0.02 m range noise).
        extrinsic: 4x4 base_link<-lidar; default: from the model's ``lidar`` site.
        nthreads: Embree threads (1 by default: the benchmark target is one core).
        substeps: physics substeps per revolution S; default ``period / model.opt.timestep``.

    Attributes: ``directions`` (rings, columns, 3) sensor-frame unit rays, ``azimuths``
    (columns,), ``elevations`` (rings,), ``column_times`` (columns,) s since scan start,
    ``column_substep`` (columns,) the substep k whose interval [k dt, (k+1) dt) holds the firing
    time, ``dynamic_columns_cast`` how many columns the last scan cast against moving geoms.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        config: LidarConfig | None = None,
        extrinsic: np.ndarray | None = None,
        nthreads: int = 1,
        substeps: int | None = None,
    ) -> None:
        self.model = model
        self.config = cfg = config if config is not None else LidarConfig()
        if extrinsic is None:
            extrinsic = lidar_extrinsic(model, data)
        extrinsic = np.asarray(extrinsic, dtype=np.float64)
        if extrinsic.shape != (4, 4) or not np.allclose(
            extrinsic[:3, :3] @ extrinsic[:3, :3].T, np.eye(3), atol=1e-6
        ):
            raise ValueError(
                "extrinsic must be a 4x4 rigid transform base_link<-lidar (orthonormal rotation), "
                f"got shape {extrinsic.shape}"
            )
        self.extrinsic = extrinsic.copy()

        if substeps is None:
            ratio = cfg.period / model.opt.timestep
            substeps = round(ratio)
            if substeps < 1 or abs(ratio - substeps) > 1e-6 * max(1.0, ratio):
                raise ValueError(
                    f"LiDAR period {cfg.period} s is not a whole number of physics steps "
                    f"({model.opt.timestep} s); pass substeps explicitly"
                )
        if not is_int(substeps) or substeps < 1:
            raise ValueError(f"substeps must be an integer >= 1, got {substeps!r}")
        self.substeps = S = int(substeps)

        self.static = StaticScene(model, data, nthreads=nthreads)
        self.dynamic = DynamicCaster(model)

        n_r, n_c = cfg.rings, cfg.columns
        self.elevations = cfg.elevations
        self.azimuths = cfg.azimuths
        self.column_times = cfg.column_times
        self.directions = cfg.directions()  # (rings, columns, 3) sensor frame
        self._elev_band = (float(self.elevations[0]), float(self.elevations[-1]))
        # column c fires in substep k = floor(c S / C), at fraction (c S - k C) / C of it (exact)
        cs = np.arange(n_c) * S
        self.column_substep = cs // n_c
        self._column_fraction = (cs - self.column_substep * n_c) / n_c
        self._bounds = np.searchsorted(self.column_substep, np.arange(S + 1))
        self._per_substep = n_c // S if n_c % S == 0 else None
        # each substep's columns sweep an azimuth sector: centre and half-width (for culling)
        first, last = self._bounds[:-1], np.maximum(self._bounds[1:] - 1, self._bounds[:-1])
        self._sector_centre = np.pi - np.pi * (first + last) / n_c
        self._sector_half = np.pi * (last - first) / n_c

        # hot path: ray (r, c) = A[r] @ B[:, c]: origin o_c and direction cos(el_r) u_c +
        # sin(el_r) w_c, with u_c, w_c the world directions of the column's horizontal ray and
        # of the sensor's z axis; one small GEMM fills the whole (rings, columns, 6) buffer.
        self._cos_el = np.cos(self.elevations)
        self._sin_el = np.sin(self.elevations)
        self._A = np.stack([np.ones(n_r), self._cos_el, self._sin_el], 1).astype(np.float32)
        self._B = np.zeros((3, n_c, 6), dtype=np.float32)
        self._rays = np.empty((n_r, n_c, 6), dtype=np.float32)
        self._cos_az = np.cos(self.azimuths)[:, None]
        self._sin_az = np.sin(self.azimuths)[:, None]
        self._noise = np.empty((n_r, n_c), dtype=np.float32)
        self._true = np.full((n_r, n_c), np.inf, dtype=np.float32)
        self._dynamic_cutoff = cfg.max_range + _DYNAMIC_CUTOFF_MARGIN
        self.unit: LidarUnit | None = None  # a unit's per-laser geometry (realism), or nominal
        # the heights the driver adds to its points (m per laser; None: none); known from the
        # sensor model, so set before any unit is drawn (set_driver_offsets) and by set_unit
        self.driver_offsets: np.ndarray | None = None
        self._t_ext = self.extrinsic[:3, 3].copy()
        # moving geoms as they were during each substep (filled by cast_dynamic)
        n_g = len(self.dynamic.geom_ids)
        self._snapshots = np.zeros((S, n_g + len(self.dynamic.body_ids), 12))
        self._have_snapshot = np.zeros(S, dtype=bool)
        self._given_poses = np.full((S, 2, 4, 4), np.nan)
        self.dynamic_columns_cast = 0

    # ------------------------------------------------------------------ per-revolution protocol
    def set_unit(self, unit: LidarUnit | None) -> None:
        """Cast as this unit's lasers are (None: the nominal geometry)."""
        if unit is not None and unit.rings != self.config.rings:
            raise ValueError(f"a unit of {unit.rings} lasers for a {self.config.rings}-ring LiDAR")
        self.unit = unit
        self.driver_offsets = None if unit is None else unit.driver_offsets

    def set_driver_offsets(self, heights: np.ndarray | None) -> None:
        """The per-laser heights (m) :meth:`points` adds, as the driver does (None: none)."""
        if heights is not None:
            heights = np.asarray(heights, dtype=np.float64)
            if heights.shape != (self.config.rings,):
                raise ValueError(
                    f"driver offsets of shape {heights.shape} for {self.config.rings} rings"
                )
        self.driver_offsets = heights

    def begin_scan(self) -> None:
        """Start a revolution: forget the moving geoms recorded for the previous one."""
        self._have_snapshot[:] = False
        self._given_poses[:] = np.nan

    def cast_dynamic(
        self,
        data: mujoco.MjData,
        k: int,
        T_a: np.ndarray | None = None,
        T_b: np.ndarray | None = None,
    ) -> None:
        """Record the moving geoms for the columns that fire during physics substep ``k``.

        Call after substep k (k = 0..S-1). The moving geoms are taken where ``data`` has them
        (after ``mj_step`` that is the kinematics of the start of the step); the columns firing
        in [k dt, (k+1) dt) are cast against exactly these poses, from the sensor pose at each
        column's firing time. The casting itself (bounding-sphere culling, then one
        ``mj_multiRay`` per surviving column) runs vectorised in :meth:`end_scan`, which knows
        every column's pose. ``T_a``, ``T_b`` (world<-base_link at the start and end of
        substep k), when given, are checked there against ``base_poses[k]`` and
        ``base_poses[k + 1]``. A no-op when the model has no moving geoms.
        """
        if not self.dynamic.active:
            return
        if not 0 <= k < self.substeps:
            raise ValueError(f"substep k must be in 0..{self.substeps - 1}, got {k}")
        self.dynamic.snapshot_into(data, self._snapshots[k])
        self._have_snapshot[k] = True
        if T_a is not None:
            self._given_poses[k, 0] = T_a
        if T_b is not None:
            self._given_poses[k, 1] = T_b

    def end_scan(
        self, base_poses: np.ndarray, rng: np.random.Generator | None = None
    ) -> np.ndarray:
        """Finish the revolution: cast every ray, add noise; ranges float32 (rings, columns).

        ``base_poses`` (S+1,4,4): world<-base_link at the substep boundaries t = k dt (k = 0..S).
        ``rng`` draws the range noise (required when ``range_noise_std > 0``; one standard
        normal per ray in (rings, columns) order, returns or not, so the stream does not depend
        on the scene). 0.0 = no return.
        """
        cfg = self.config
        poses = np.asarray(base_poses, dtype=np.float64)
        if poses.shape != (self.substeps + 1, 4, 4):
            raise ValueError(
                f"base_poses must have shape ({self.substeps + 1}, 4, 4) (world<-base_link at "
                f"the {self.substeps + 1} substep boundaries of the revolution), got {poses.shape}"
            )
        if cfg.range_noise_std > 0 and rng is None:
            raise TypeError("end_scan needs rng (a numpy Generator) when range_noise_std > 0")
        # 1. each column's sensor pose at its firing time: R_c [R_ext | t_ext] -> (C, 3, 4)
        seg = PoseSegments(poses[:-1], poses[1:])
        R_sensor, origins = self._column_poses(seg)
        u = self._cos_az * R_sensor[:, :, 0] + self._sin_az * R_sensor[:, :, 1]
        w = R_sensor[:, :, 2]
        # 2. every static ray in one Embree call
        unit = self.unit
        if unit is None:
            B = self._B
            B[0, :, :3] = origins
            B[1, :, 3:] = u
            B[2, :, 3:] = w
            np.matmul(self._A, B.reshape(3, -1), out=self._rays.reshape(len(self._A), -1))
        else:  # each laser's own elevation, azimuth and origin height
            unit.fill_rays(origins, u, w, self._rays)
        surface = None
        if unit is not None and unit.needs_surface:
            surface = self.static.cast_rays_with_surface(self._rays)
            self._true[:] = surface[0]
        else:
            self._true[:] = self.static.cast_rays(self._rays)
        # 3. moving geoms, only for the columns whose rays can reach one; the nearer hit wins
        self._cast_dynamic_columns(poses, seg, origins, R_sensor, u, w)
        # 4. range noise on returns; misses and out-of-range returns become 0
        if unit is not None:
            return unit.measure(self._true, self._rays, surface, rng)
        ranges = self._true.copy()
        if cfg.range_noise_std > 0:
            rng.standard_normal(dtype=np.float32, out=self._noise)
            self._noise *= np.float32(cfg.range_noise_std)
            ranges += self._noise
        valid = ranges >= cfg.min_range
        valid &= ranges <= cfg.max_range
        np.copyto(ranges, np.float32(0.0), where=~valid)
        return ranges

    def _cast_dynamic_columns(
        self,
        poses: np.ndarray,
        seg: PoseSegments,
        origins: np.ndarray,
        R_sensor: np.ndarray,
        u: np.ndarray,
        w: np.ndarray,
    ) -> None:
        self.dynamic_columns_cast = 0
        todo = self._have_snapshot
        if not self.dynamic.active or not todo.any():
            return
        # poses handed to cast_dynamic (NaN where none were) must be the ones of base_poses
        given = self._given_poses
        bad = (np.abs(given[:, 0] - poses[:-1]) > 1e-9) | (np.abs(given[:, 1] - poses[1:]) > 1e-9)
        bad = bad.any(axis=(1, 2))
        if bad.any():
            raise ValueError(
                f"cast_dynamic got poses for substep(s) {np.flatnonzero(bad).tolist()} that "
                "differ from end_scan's base_poses[k], base_poses[k + 1]"
            )
        # coarse cull per substep: sensor pose at its start, widened by its motion in it
        first = self._bounds[:-1]
        rot0, org0 = R_sensor[first], origins[first]
        # the origin strays from org0 by at most |p_b - p_a| + angle |t_ext| in the substep
        dp = np.linalg.norm(poses[1:, :3, 3] - poses[:-1, :3, 3], axis=-1)
        moved = dp + seg.angle * np.linalg.norm(self._t_ext)
        n_g = len(self.dynamic.geom_ids)
        coarse = self.dynamic.cull(
            self._snapshots[:, :n_g, :3],
            org0,
            rot0,
            self._sector_centre,
            self._elev_band,
            self._dynamic_cutoff,
            azimuth_tolerance=self._sector_half,
            rotation_margin=seg.angle,
            translation_margin=moved,
        )  # (S, G)
        # per column of those substeps: can its half-plane of rays reach a candidate geom?
        steps = np.flatnonzero(todo & coarse.any(axis=1))
        if not len(steps):
            return
        ends = self.dynamic.segment_ends(self._snapshots[steps])  # (n, 2G, 3)
        if self._per_substep is not None:  # equal blocks of columns: one batched test
            n = self._per_substep
            cols = (steps[:, None] * n + np.arange(n)).reshape(-1)
            shape = (len(steps), n, 3)
            fans = self.dynamic.fan_mask(
                ends, origins[cols].reshape(shape), u[cols].reshape(shape), w[cols].reshape(shape)
            ).reshape(len(cols), -1)
        else:
            blocks = [np.arange(self._bounds[k], self._bounds[k + 1]) for k in steps]
            fans = np.concatenate(
                [
                    self.dynamic.fan_mask(e, origins[b], u[b], w[b])
                    for e, b in zip(ends, blocks, strict=True)
                ]
            )
            cols = np.concatenate(blocks)
        k_col = self.column_substep[cols]
        keep = (fans & coarse[k_col]).any(axis=1)
        cols, k_col = cols[keep], k_col[keep]
        self.dynamic_columns_cast = len(cols)
        if not len(cols):
            return
        if self.unit is None:
            dirs = (
                self._cos_el[None, :, None] * u[cols, None, :]
                + self._sin_el[None, :, None] * w[cols, None, :]
            )
        else:  # the lasers' own directions (their origin heights, < 12 mm, are not applied)
            dirs = self.unit.directions(u[cols], w[cols])
        hits = np.empty((len(cols), len(self._cos_el)))
        for k in np.unique(k_col):  # one snapshot load per substep
            sel = k_col == k
            hits[sel] = self.dynamic.cast_snapshot(
                self._snapshots[k], origins[cols[sel]], dirs[sel], self._dynamic_cutoff
            )
        self._true[:, cols] = np.minimum(self._true[:, cols], hits.T)

    def scan(
        self,
        data: mujoco.MjData,
        base_poses: np.ndarray,
        rng: np.random.Generator | None = None,
    ) -> np.ndarray:
        """A whole revolution against the moving geoms as they are in ``data`` now.

        Convenience for tests, tools and benchmarks (the env interleaves the calls with physics).
        """
        self.begin_scan()
        for k in range(self.substeps):
            self.cast_dynamic(data, k)
        return self.end_scan(base_poses, rng)

    # ------------------------------------------------------------------ outputs
    @property
    def last_true_ranges(self) -> np.ndarray:
        """(rings, columns) float32 noise-free ranges of the last scan, inf = nothing hit.

        A view of an internal buffer that the next scan overwrites.
        """
        return self._true

    def sensor_poses(self, base_poses: np.ndarray) -> np.ndarray:
        """(columns, 4, 4) world<-lidar at each column's firing time, from (S+1,4,4) base poses."""
        poses = np.asarray(base_poses, dtype=np.float64)
        R, p = self._column_poses(PoseSegments(poses[:-1], poses[1:]))
        T = np.zeros((len(p), 4, 4))
        T[:, :3, :3] = R
        T[:, :3, 3] = p
        T[:, 3, 3] = 1.0
        return T

    def _column_poses(self, seg: PoseSegments) -> tuple[np.ndarray, np.ndarray]:
        """world<-lidar rotation (C,3,3) and origin (C,3) of every column at its firing time."""
        Y, p = seg.evaluate(
            self.column_substep, self._column_fraction, self.extrinsic[:3, :], self._per_substep
        )
        return Y[:, :, :3], p + Y[:, :, 3]

    def points(self, ranges: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Returns as points: ``(points (M,3) float64 lidar frame, times (M,) s, rings (M,))``.

        No-returns (0) are dropped; points are ordered ring by ring, then by column. Each point
        is in the sensor frame at its column's firing time ``times`` (s since scan start), with
        the driver's known per-laser origin heights added (:mod:`.lidar_points`).
        """
        ranges = check_ranges(ranges, self.config)
        return ranges_to_points(ranges, self.directions, self.column_times, self.driver_offsets)

    def intensity(self, ranges: np.ndarray) -> np.ndarray:
        """Synthetic intensity (rings, columns) float32, as in the seed's Webots plugin.

        ``255 (1 - r / max_range)``: higher when closer; 0 for no-returns.
        """
        return synthetic_intensity(check_ranges(ranges, self.config), self.config.max_range)
