"""Mixed pixels: a beam whose footprint straddles a depth edge returns a mix of both surfaces.

Each laser's spot is ``divergence`` wide across the scan; two neighbouring columns of a ring are
``spacing`` apart (0.2° at 10 Hz). A depth edge between them lies somewhere in that gap: where
exactly the cast does not say, so its place is drawn uniformly (one draw per column pair). A
beam whose spot reaches over the edge gets the fraction ``f`` of its light from the other
surface. Its two echoes have the energies ``(1 - f) ρ₁ cos θ₁ / r₁²`` and ``f ρ₂ cos θ₂ / r₂²``
(the laser range equation); closer than ``merge`` along the beam they are one pulse, reported at
the energy-weighted range (the "veil" points between an edge and its background, Hebert &
Krotkov 1992); farther apart the stronger echo wins (the VLP-16's strongest-return mode). Beyond
an edge into nothing the lost fraction only weakens the echo, which may then drop out.

An edge is where two neighbours' ranges differ by more than ``edge_tol`` and one hit is off
the other's plane by more than that (a continuous surface, however oblique, mixes nothing), or
one of the two is a person.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_MIN_COS = 1e-3
#: a neighbour's hit this far (m) off this hit's plane is another surface; far below the hall's
#: depth edges, far above the floor field's kinks between triangles
EDGE_TOLERANCE_M = 0.01


@njit(cache=True, nogil=True)
def _echo(t, t_static, normals, rays, faces, rho, i, j):
    """(energy ρ cos θ / r², is it a person) of ray (i, j)'s unmixed echo; inf t: (0, False)."""
    if not t < np.inf:
        return 0.0, False
    if t < t_static[i, j]:
        return rho[rho.shape[0] - 1] / (t * t), True
    dot = normals[i, j, 0] * rays[i, j, 3] + normals[i, j, 1] * rays[i, j, 4]
    dot += normals[i, j, 2] * rays[i, j, 5]
    return rho[faces[i, j]] * max(abs(dot), _MIN_COS) / (t * t), False


@njit(cache=True, nogil=True)
def _on_plane_of(a, b, t_a, t_b, normals, rays, i, tol):
    """Whether ray b's hit lies on the plane of ray a's hit (within ``tol`` along ray b)."""
    nx, ny, nz = normals[i, a, 0], normals[i, a, 1], normals[i, a, 2]
    px = rays[i, a, 0] + t_a * rays[i, a, 3] - rays[i, b, 0]
    py = rays[i, a, 1] + t_a * rays[i, a, 4] - rays[i, b, 1]
    pz = rays[i, a, 2] + t_a * rays[i, a, 5] - rays[i, b, 2]
    den = nx * rays[i, b, 3] + ny * rays[i, b, 4] + nz * rays[i, b, 5]
    if abs(den) < 1e-9:
        return False
    return abs((nx * px + ny * py + nz * pz) / den - t_b) <= tol


@njit(cache=True, nogil=True)
def echoes(
    true, rays, t_static, normals, faces, rho, uniform, mix, half_width, spacing, merge,
    edge_tol, t_out, energy,
):  # fmt: skip
    """Write each ray's echo range into ``t_out`` (inf: none) and its energy ρ cos θ / r² into
    ``energy`` (both (R, C) float32), mixed at depth edges when ``mix``. ``true``: the cast's
    distances (inf: nothing), ``t_static``, ``normals``, ``faces``: the static scene's hits,
    ``rho``: per-face reflectivity with the people's appended, ``uniform`` (R, C): the edge
    places' draws, ``half_width`` and ``spacing`` (rad), ``merge`` and ``edge_tol`` (m)."""
    n_rings, n_cols = true.shape
    for i in range(n_rings):
        for j in range(n_cols):
            t_out[i, j] = true[i, j]
            energy[i, j] = _echo(true[i, j], t_static, normals, rays, faces, rho, i, j)[0]
    if not mix:
        return
    for i in range(n_rings):
        e2 = energy[i, 0]
        for j in range(n_cols - 1):
            t1, t2 = true[i, j], true[i, j + 1]
            e1, e2 = e2, energy[i, j + 1]  # the unmixed echoes (mixing writes behind)
            if not (t1 < np.inf or t2 < np.inf):
                continue
            if t1 < np.inf and t2 < np.inf:
                if abs(t1 - t2) <= edge_tol:
                    continue  # one surface, or two so close that mixing moves nothing
                p1, p2 = t1 < t_static[i, j], t2 < t_static[i, j + 1]
                if not (p1 or p2) and _on_plane_of(j, j + 1, t1, t2, normals, rays, i, edge_tol):
                    if _on_plane_of(j + 1, j, t2, t1, normals, rays, i, edge_tol):
                        continue
            edge = uniform[i, j] * spacing  # the edge's angle past column j
            if edge < half_width:  # column j's spot reaches over the edge
                f = (half_width - edge) / (2.0 * half_width)
                k, t_self, e_self, t_other, e_other = j, t1, e1, t2, e2
            elif edge > spacing - half_width:  # column j + 1's spot reaches back over it
                f = (edge - spacing + half_width) / (2.0 * half_width)
                k, t_self, e_self, t_other, e_other = j + 1, t2, e2, t1, e1
            else:
                continue
            mine, theirs = (1.0 - f) * e_self, f * e_other
            if t_self < np.inf and t_other < np.inf and abs(t_self - t_other) < merge:
                t_out[i, k] = (mine * t_self + theirs * t_other) / (mine + theirs)
                energy[i, k] = mine + theirs
            elif theirs > mine:
                t_out[i, k] = t_other
                energy[i, k] = theirs
            else:
                energy[i, k] = mine
