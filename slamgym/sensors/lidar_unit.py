"""LidarUnit: one real VLP-16's lasers as they are, and how its echoes become ranges.

The nominal sensor (``Vlp16`` with no unit) casts every laser from one origin along its nominal
elevation and reports the true range plus Gaussian noise. A unit differs, per
:class:`~slamgym.realism.LidarRealism`:

* geometry: each laser leaves the rotor at its own height (the manual's per-laser table, which
  the driver corrects for) and has its own elevation, azimuth and range offset errors left
  after factory calibration (which the driver does not know);
* the echo: a spot straddling a depth edge mixes both surfaces (:mod:`.mixed_pixels`), range
  noise grows as the echo weakens on an oblique surface, weak echoes
  (dark, far or grazing: reflectivity x cos(incidence) / range^2 below the detector's
  threshold) are lost, and ranges are reported in the packet's 2 mm steps.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from slamgym.realism import VLP16_VERTICAL_OFFSETS_M, LidarRealism
from slamgym.sensors.mixed_pixels import EDGE_TOLERANCE_M, echoes
from slamgym.sensors.reflectivity import PERSON_REFLECTIVITY, material_reflectivity

#: cos(incidence) floor, against dividing by zero (a grazing echo is lost to the dropout first)
_MIN_COS = 1e-3


class LidarUnit:
    """Per-laser arrays are (rings,), ascending elevation.

    ``elevations`` (rad, true), ``azimuth_offsets`` (rad, true minus nominal azimuth),
    ``origin_heights`` (m, true height of each laser's origin along the sensor's z),
    ``driver_offsets`` (m, the heights the driver adds to its points), ``range_offsets`` (m,
    true minus reported range bias), ``face_reflectivity`` (the static scene's triangles'
    diffuse reflectivity, 0-1, needed for dropout and mixed pixels), ``person_reflectivity``
    for the moving geoms, ``noise_std`` (m) the range noise at normal incidence,
    ``min_range`` / ``max_range`` (m). With the echo modelled
    (:attr:`~slamgym.realism.LidarRealism.echo`) each :meth:`measure` also leaves the echoes'
    calibrated reflectivity in ``reflectivity``.
    """

    def __init__(
        self,
        realism: LidarRealism,
        elevations: np.ndarray,
        azimuth_offsets: np.ndarray,
        origin_heights: np.ndarray,
        driver_offsets: np.ndarray,
        range_offsets: np.ndarray,
        face_reflectivity: np.ndarray | None,
        person_reflectivity: float,
        noise_std: float,
        min_range: float,
        max_range: float,
    ) -> None:
        self.realism = realism
        self.rings = len(elevations)
        el = np.asarray(elevations, dtype=np.float64)
        az = np.asarray(azimuth_offsets, dtype=np.float64)
        self.driver_offsets = np.asarray(driver_offsets, dtype=np.float64)
        self._coef = np.stack(
            [np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=1
        )  # (R, 3): weights of u, v, w in each laser's direction
        self._heights = np.asarray(origin_heights, dtype=np.float64)
        self._range_offsets = np.asarray(range_offsets, dtype=np.float32)[:, None]
        self.needs_surface = realism.surface
        if realism.echo and face_reflectivity is None:
            raise ValueError("dropout and mixed pixels need the static scene's face_reflectivity")
        self._face_rho = (
            None
            if face_reflectivity is None
            else np.append(
                np.asarray(face_reflectivity, dtype=np.float32), np.float32(person_reflectivity)
            )
        )  # the last entry: moving geoms
        # echo energy rho cos / r^2 below this is lost
        self._threshold = realism.threshold_reflectivity / realism.threshold_range_m**2
        self._limits = (np.float32(min_range), np.float32(max_range))
        self._sigma = np.float32(noise_std)
        self._noise: np.ndarray | None = None
        # stand-ins the compiled loop takes but never reads when there is no surface
        self._no_rho = np.zeros(1, dtype=np.float32)
        self._no_normals = np.zeros((1, 1, 3), dtype=np.float32)
        self._no_faces = np.zeros((1, 1), dtype=np.int64)
        self._no_energy = np.zeros((1, 1), dtype=np.float32)
        self._uniform = np.zeros((1, 1))
        self._half_width = 0.5e-3 * realism.beam_divergence_mrad
        #: the last scan's calibrated reflectivity (R, C) uint8, when the echo is modelled
        self.reflectivity: np.ndarray | None = None

    def fill_rays(self, origins, u, w, out: np.ndarray) -> None:
        """World rays (R, C, 6) float32 of every laser at every column's pose: ``origins``,
        ``u`` (the column's horizontal direction), ``w`` (the sensor's z axis), each (C, 3)."""
        _fill_rays(self._coef, self._heights, origins, u, w, out)

    def directions(self, u: np.ndarray, w: np.ndarray) -> np.ndarray:
        """(n, R, 3) world directions of every laser for columns with ``u``, ``w`` (n, 3)."""
        v = np.cross(w, u)
        a, b, c = self._coef.T
        return (
            a[None, :, None] * u[:, None, :]
            + b[None, :, None] * v[:, None, :]
            + c[None, :, None] * w[:, None, :]
        )

    def measure(self, true, rays, surface, rng: np.random.Generator) -> np.ndarray:
        """Reported ranges (R, C) float32 (0 = no return) of the true hit distances ``true``
        (inf = nothing hit), the cast ``rays`` and ``surface`` = (static-scene distances,
        hit normals, hit faces) or None; one standard normal drawn per ray, then (with mixed
        pixels) one uniform per ray for the depth edges' places."""
        lid = self.realism
        if self._noise is None or self._noise.shape != true.shape:
            self._noise = np.empty(true.shape, dtype=np.float32)
            self._uniform = np.empty(true.shape, dtype=np.float64)
            self._echo = np.empty(true.shape, dtype=np.float32)
            self._energy = np.empty(true.shape, dtype=np.float32)
        out = np.empty(true.shape, dtype=np.float32)  # a new array: observations are kept
        rng.standard_normal(dtype=np.float32, out=self._noise)
        if surface is None:  # no surface effect: nothing of the surface is read
            t_static, normals, faces = true, self._no_normals, self._no_faces
        else:
            t_static, normals, faces = surface
        t_echo, energy = true, self._no_energy
        if surface is not None and self._face_rho is not None:
            if lid.mixed_pixels:
                rng.random(out=self._uniform)
            t_echo, energy = self._echo, self._energy
            echoes(
                true, rays, t_static, normals, faces, self._face_rho, self._uniform,
                lid.mixed_pixels, self._half_width, 2.0 * np.pi / true.shape[1],
                lid.echo_merge_m, EDGE_TOLERANCE_M, t_echo, energy,
            )  # fmt: skip
        _measure(
            true, t_echo, energy, rays, t_static, normals, faces, self._noise,
            self._range_offsets[:, 0], self._sigma, surface is not None, lid.incidence_noise,
            self._threshold if lid.dropout else 0.0, np.float32(lid.range_resolution_m),
            *self._limits, out,
        )  # fmt: skip
        self.reflectivity = None
        if energy is not self._no_energy:
            self.reflectivity = calibrated_reflectivity(out, t_echo, energy)
        return out


def calibrated_reflectivity(ranges, t_echo, energy) -> np.ndarray:
    """(R, C) uint8: the VLP-16's calibrated reflectivity of each reported echo, "0 to 100 for
    reflectivities from 0 % to 100 %" of diffuse reflectors (manual §6.1): the echo energy
    times r² (the range compensation), i.e. 100 ρ cos θ for one surface; 0 where no return."""
    out = np.empty(ranges.shape, dtype=np.uint8)
    _reflectivity(ranges, t_echo, energy, out)
    return out


@njit(cache=True, nogil=True)
def _reflectivity(ranges, t_echo, energy, out):
    """calibrated_reflectivity's loop: rint(100 e r²) in float32, clipped to 0..255."""
    hundred = np.float32(100.0)
    for i in range(ranges.shape[0]):
        for j in range(ranges.shape[1]):
            if not ranges[i, j] > 0:
                out[i, j] = 0
                continue
            t = t_echo[i, j]
            value = np.rint(hundred * energy[i, j] * (t * t))
            out[i, j] = np.uint8(min(max(value, np.float32(0.0)), np.float32(255.0)))


@njit(cache=True, nogil=True)
def _measure(
    true, t_echo, energy, rays, t_static, normals, faces, noise, offsets, sigma0, with_surface,
    incidence, threshold, resolution, lo, hi, out,
):  # fmt: skip
    """The reported range of every ray's echo ``t_echo`` (see LidarUnit.measure): range
    offset, noise sigma0 / cos(incidence) when ``incidence`` (the echo's amplitude, and with it
    the timing's signal-to-noise ratio, falls as cos(incidence)), dropout of echoes whose
    ``energy`` (reflectivity * cos(incidence) / r^2) is below ``threshold`` (0: none),
    quantisation to ``resolution`` (0: none), and the range limits (out of them: 0)."""
    for i in range(true.shape[0]):
        for j in range(true.shape[1]):
            t = t_echo[i, j]
            if not t < np.inf:
                out[i, j] = 0.0
                continue
            cos = 1.0
            if incidence and true[i, j] < np.inf and not true[i, j] < t_static[i, j]:
                dot = (
                    normals[i, j, 0] * rays[i, j, 3]
                    + normals[i, j, 1] * rays[i, j, 4]
                    + normals[i, j, 2] * rays[i, j, 5]
                )
                cos = max(abs(dot), _MIN_COS)
            sigma = sigma0 / cos if incidence else sigma0
            if threshold > 0.0 and energy[i, j] < threshold:
                out[i, j] = 0.0
                continue
            r = t + offsets[i] + noise[i, j] * sigma
            if resolution > 0.0:
                r = np.float32(round(r / resolution)) * resolution
            out[i, j] = r if lo <= r <= hi else 0.0


@njit(cache=True, nogil=True)
def _fill_rays(coef, heights, origins, u, w, out):
    """out[r, c] = [origin_c + h_r w_c, a_r u_c + b_r v_c + c_r w_c] with v_c = w_c x u_c (the
    horizontal direction 90° counter-clockwise of u_c), in float32."""
    for c in range(origins.shape[0]):
        ux, uy, uz = u[c, 0], u[c, 1], u[c, 2]
        wx, wy, wz = w[c, 0], w[c, 1], w[c, 2]
        vx, vy, vz = wy * uz - wz * uy, wz * ux - wx * uz, wx * uy - wy * ux
        for r in range(coef.shape[0]):
            a, b, k, h = coef[r, 0], coef[r, 1], coef[r, 2], heights[r]
            out[r, c, 0] = origins[c, 0] + h * wx
            out[r, c, 1] = origins[c, 1] + h * wy
            out[r, c, 2] = origins[c, 2] + h * wz
            out[r, c, 3] = a * ux + b * vx + k * wx
            out[r, c, 4] = a * uy + b * vy + k * wy
            out[r, c, 5] = a * uz + b * vz + k * wz


def driver_heights(realism: LidarRealism, rings: int) -> np.ndarray:
    """The per-laser origin heights (m) of ``realism``'s VLP-16, which its driver adds to the
    points (the manual's table, known, not drawn); zeros without ``vertical_offsets``."""
    if not realism.vertical_offsets:
        return np.zeros(rings)
    if rings != len(VLP16_VERTICAL_OFFSETS_M):
        raise ValueError(f"the VLP-16 offset table has 16 lasers; the LiDAR has {rings}")
    return np.asarray(VLP16_VERTICAL_OFFSETS_M, dtype=np.float64)


def build_lidar_unit(lidar, model, realism: LidarRealism, draws) -> LidarUnit:
    """The unit of ``draws`` (:class:`~slamgym.realism.UnitDraws`) for the :class:`Vlp16`
    ``lidar`` in ``model``."""
    cfg = lidar.config
    heights = driver_heights(realism, cfg.rings)
    faces = None
    if realism.echo:
        geoms = np.asarray(lidar.static.face_geom)
        seen, index = np.unique(geoms, return_inverse=True)
        rho = np.array([material_reflectivity(model, int(g)) for g in seen])
        faces = rho[index.reshape(-1)] if len(geoms) else np.zeros(0)
    return LidarUnit(
        realism,
        elevations=lidar.elevations + np.asarray(draws.elevation_error_rad),
        azimuth_offsets=np.asarray(draws.azimuth_error_rad),
        origin_heights=heights,
        driver_offsets=heights,
        range_offsets=np.asarray(draws.range_offset_m),
        face_reflectivity=faces,
        person_reflectivity=PERSON_REFLECTIVITY,
        noise_std=cfg.range_noise_std,
        min_range=cfg.min_range,
        max_range=cfg.max_range,
    )
