"""An uneven hall floor: a seeded random height field within DIN 18202's flatness tolerance.

No published spectrum of concrete hall floors was found (docs/realism_sources.md §7), so the
floor is built as a construction, checked against the standard that such floors are built to:

* its shape is an isotropic Gaussian random field whose profiles have ISO 8608's spectral form
  G(n) ∝ n^-w with the standard's waviness w = 2 (ISO 8608 is for roads; only the form is used);
* its amplitude is set so that the floor just meets DIN 18202 Table 3 (row 3, "flächenfertige
  Böden", the standard class of industrial floors; row 4 on request): at each measuring distance
  L of the table, ``quantile`` of the straightedge gaps (Stichmaße) along the floor's x and y
  lines are at the table's limit or below, and at the binding distance exactly at it.

The field is a function of the hall's rectangle, the grid spacing and a seed: every episode
drives the same hall, as a real robot does. Between grid points the floor is the two triangles
per cell MuJoCo's height fields use (split along the cell's (x-, y-)-(x+, y+) diagonal), so
:meth:`FloorField.height_at` is exactly the surface the wheels and the LiDAR meet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

#: DIN 18202:2019 Table 3, limits of the straightedge gap (m) by measuring distance (m), second
#: hand (two agreeing transcriptions, docs/realism_sources.md §7). The 0.1 m column (2 mm / 1 mm)
#: is left out: a grid of 0.1 m spacing has no point between two at 0.1 m.
DIN18202_TABLE3 = {
    3: ((1.0, 0.004), (4.0, 0.010), (10.0, 0.012), (15.0, 0.015)),
    4: ((1.0, 0.003), (4.0, 0.009), (10.0, 0.012), (15.0, 0.015)),
}
#: ISO 8608's waviness (the exponent of its displacement PSD); used for the field's shape only
ISO8608_WAVINESS = 2.0


@dataclass(frozen=True)
class FloorField:
    """Heights (m) on a regular grid: ``heights[i, j]`` at ``(x0 + j s, y0 + i s)``."""

    heights: np.ndarray  # (ny, nx)
    x0: float
    y0: float
    spacing: float

    @property
    def shape(self) -> tuple[int, int]:
        return self.heights.shape

    def block(self, x_lo: float, x_hi: float, y_lo: float, y_hi: float) -> np.ndarray:
        """The heights of the grid points in the rectangle, which must lie on grid lines."""
        j0, j1 = (self._index(v, self.x0, "x") for v in (x_lo, x_hi))
        i0, i1 = (self._index(v, self.y0, "y") for v in (y_lo, y_hi))
        ny, nx = self.shape
        if not (0 <= j0 < j1 < nx and 0 <= i0 < i1 < ny):
            raise ValueError(
                f"rectangle x {x_lo}..{x_hi}, y {y_lo}..{y_hi} m is not inside the floor's grid "
                f"x {self.x0}..{self.x0 + (nx - 1) * self.spacing}, "
                f"y {self.y0}..{self.y0 + (ny - 1) * self.spacing}"
            )
        return self.heights[i0 : i1 + 1, j0 : j1 + 1]

    def _index(self, v: float, origin: float, axis: str) -> int:
        k = (v - origin) / self.spacing
        if abs(k - round(k)) > 1e-6:
            raise ValueError(
                f"floor edge {axis} = {v} m is not on the floor's {self.spacing} m grid "
                f"(origin {origin} m); floor pieces must start and end on grid lines"
            )
        return int(round(k))

    def height_at(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The surface's height at world (x, y): MuJoCo's two triangles per cell. Points
        outside the grid get the nearest edge's height."""
        h, s = self.heights, self.spacing
        ny, nx = h.shape
        u = np.clip((np.asarray(x, dtype=float) - self.x0) / s, 0.0, nx - 1.0)
        v = np.clip((np.asarray(y, dtype=float) - self.y0) / s, 0.0, ny - 1.0)
        j = np.minimum(np.floor(u).astype(int), nx - 2)
        i = np.minimum(np.floor(v).astype(int), ny - 2)
        fu, fv = u - j, v - i
        h00, h01 = h[i, j], h[i, j + 1]
        h10, h11 = h[i + 1, j], h[i + 1, j + 1]
        lower = fu >= fv  # below the diagonal: corners (0,0), (0,1), (1,1)
        return np.where(
            lower,
            h00 + fu * (h01 - h00) + fv * (h11 - h01),
            h00 + fv * (h10 - h00) + fu * (h11 - h10),
        )


def straightedge_gaps(profiles: np.ndarray, spacing: float, distance: float) -> np.ndarray:
    """The gaps (m) under a straightedge resting on two points ``distance`` apart, for every
    start along each profile (rows of ``profiles``, samples ``spacing`` apart): the deepest
    point of the floor below the chord between the two supports (0 when none is below)."""
    n = int(round(distance / spacing))
    if n < 2 or n >= profiles.shape[1]:
        raise ValueError(
            f"measuring distance {distance} m needs 2..{profiles.shape[1] - 1} grid steps of "
            f"{spacing} m; got {n}"
        )
    frac = np.arange(1, n) / n
    out = []
    for row in profiles:
        w = np.lib.stride_tricks.sliding_window_view(row, n + 1)
        chord = w[:, :1] + (w[:, -1:] - w[:, :1]) * frac
        out.append(np.maximum((chord - w[:, 1:-1]).max(axis=1), 0.0))
    return np.concatenate(out)


def din_ratio(heights: np.ndarray, spacing: float, row: int, quantile: float) -> np.ndarray:
    """For each measuring distance of DIN 18202 Table 3 ``row``: the ``quantile`` of the
    straightedge gaps along x and y lines over the limit (1 = at the limit)."""
    ratios = []
    for distance, limit in DIN18202_TABLE3[row]:
        gaps = np.concatenate(
            [
                straightedge_gaps(heights, spacing, distance),
                straightedge_gaps(heights.T, spacing, distance),
            ]
        )
        ratios.append(float(np.quantile(gaps, quantile)) / limit)
    return np.array(ratios)


def random_field(shape: tuple[int, int], spacing: float, rng: np.random.Generator) -> np.ndarray:
    """A zero-mean isotropic Gaussian field (arbitrary scale) whose profiles have the PSD form
    n^-w (w = ISO 8608's 2): a 2-D spectrum ∝ |k|^-(w+1). Synthesised on a grid twice the
    size, so the FFT's wrap-around lies outside the returned part."""
    ny, nx = shape
    big = (2 * ny, 2 * nx)
    ky = np.fft.fftfreq(big[0], d=spacing)
    kx = np.fft.rfftfreq(big[1], d=spacing)
    k = np.hypot(ky[:, None], kx[None, :])
    amp = np.zeros_like(k)
    amp[k > 0] = k[k > 0] ** (-(ISO8608_WAVINESS + 1.0) / 2.0)
    white = np.fft.rfft2(rng.standard_normal(big))
    field = np.fft.irfft2(white * amp, s=big)[:ny, :nx]
    return field - field.mean()


@lru_cache(maxsize=8)
def din18202_floor(
    x0: float, y0: float, x1: float, y1: float, spacing: float, row: int, quantile: float, seed: int
) -> FloorField:
    """The hall floor over [x0, x1] x [y0, y1] (m): see the module docstring."""
    if row not in DIN18202_TABLE3:
        raise ValueError(f"DIN 18202 row {row!r}; expected one of {sorted(DIN18202_TABLE3)}")
    if not (0.0 < quantile < 1.0):
        raise ValueError(f"quantile {quantile!r}; expected in (0, 1)")
    if not (math.isfinite(spacing) and 0.01 <= spacing <= 0.5):
        raise ValueError(f"floor grid spacing {spacing!r} m; expected 0.01..0.5")
    nx = int(round((x1 - x0) / spacing)) + 1
    ny = int(round((y1 - y0) / spacing)) + 1
    if abs((nx - 1) * spacing - (x1 - x0)) > 1e-6 or abs((ny - 1) * spacing - (y1 - y0)) > 1e-6:
        raise ValueError(f"floor x {x0}..{x1}, y {y0}..{y1} m is not a whole number of {spacing} m")
    field = random_field((ny, nx), spacing, np.random.default_rng(seed))
    field /= din_ratio(field, spacing, row, quantile).max()
    field.setflags(write=False)
    return FloorField(field, float(x0), float(y0), float(spacing))
