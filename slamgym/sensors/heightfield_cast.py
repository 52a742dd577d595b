"""Rays against MuJoCo height fields, cell by cell: the uneven floor without its triangles in
the Embree scene.

A hall floor on a 0.1 m grid is ~380,000 triangles; in Embree's BVH they make every ray that
runs low over the floor (the LiDAR's downward rings, nearly all of a scan) traverse deep, which
costs more than the rest of the hall. A height field is a grid, so a ray needs only the cells
it crosses inside the floor's thin height band: it enters the band at the highest point, leaves
it at the lowest, and between them a grid walk visits a few cells (tens for a grazing ring),
each two triangles split along the (x-, y-)-(x+, y+) diagonal as MuJoCo's collision and
``mj_ray`` do. The same surface, met exactly (tested against ``mj_ray``).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from numba import njit


class HeightFields:
    """The axis-aligned height-field geoms of ``geom_ids`` in their world poses.

    ``cast(rays, t, normals, faces, face_base)``: for each ray (..., 6) float32 that meets a
    height field before ``t`` (float32, in place), writes the hit distance, its triangle's unit
    normal and ``face_base + k`` (k = the field's index in ``geom_ids``).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, geom_ids) -> None:
        self.geom_ids = np.asarray(geom_ids, dtype=np.intp)
        n = len(self.geom_ids)
        # per field: x0, y0 (corner), dx, dy (cell), z0 (base of the elevation), zmin, zmax
        self._params = np.zeros((n, 7))
        self._shape = np.zeros((n, 2), dtype=np.int64)  # nrow, ncol
        self._adr = np.zeros(n, dtype=np.int64)
        heights = []
        offset = 0
        for k, g in enumerate(self.geom_ids):
            mat = data.geom_xmat[g].reshape(3, 3)
            if not np.allclose(mat, np.eye(3), atol=1e-12):
                raise ValueError(
                    f"height field geom {g} is rotated; only level, axis-aligned ones are cast"
                )
            hid = int(model.geom_dataid[g])
            nrow, ncol = int(model.hfield_nrow[hid]), int(model.hfield_ncol[hid])
            sx, sy, sz, _ = model.hfield_size[hid]
            adr = int(model.hfield_adr[hid])
            z = model.hfield_data[adr : adr + nrow * ncol].astype(np.float64) * sz
            px, py, pz = data.geom_xpos[g]
            self._params[k] = (
                px - sx, py - sy, 2 * sx / (ncol - 1), 2 * sy / (nrow - 1), pz,
                pz + z.min(), pz + z.max(),
            )  # fmt: skip
            self._shape[k] = (nrow, ncol)
            self._adr[k] = offset
            heights.append(z)
            offset += len(z)
        self._heights = np.concatenate(heights) if heights else np.zeros(0)
        self._scratch = None  # the normals and faces cast_distances does not return

    def __len__(self) -> int:
        return len(self.geom_ids)

    def cast(self, rays, t, normals, faces, face_base: int) -> None:
        if len(self):
            _cast(
                rays.reshape(-1, 6), t.reshape(-1), normals.reshape(-1, 3), faces.reshape(-1),
                face_base, self._params, self._shape, self._adr, self._heights,
            )  # fmt: skip

    def cast_distances(self, rays, t) -> None:
        """As :meth:`cast`, distances only."""
        if len(self):
            n = t.size
            if self._scratch is None or len(self._scratch[1]) != n:  # reused: a hot path
                self._scratch = (np.empty((n, 3), np.float32), np.empty(n, np.int64))
            _cast(
                rays.reshape(-1, 6), t.reshape(-1), *self._scratch, 0, self._params,
                self._shape, self._adr, self._heights,
            )  # fmt: skip


@njit(cache=True, nogil=True)
def _triangle(ox, oy, oz, dx, dy, dz, ax, ay, az, bx, by, bz, cx, cy, cz):
    """Möller-Trumbore: (distance, nx, ny, nz) of the ray's hit on triangle abc (upward unit
    normal), distance inf on a miss."""
    e1x, e1y, e1z = bx - ax, by - ay, bz - az
    e2x, e2y, e2z = cx - ax, cy - ay, cz - az
    px, py, pz = dy * e2z - dz * e2y, dz * e2x - dx * e2z, dx * e2y - dy * e2x
    det = e1x * px + e1y * py + e1z * pz
    if abs(det) < 1e-15:
        return math.inf, 0.0, 0.0, 1.0
    inv = 1.0 / det
    sx, sy, sz = ox - ax, oy - ay, oz - az
    u = (sx * px + sy * py + sz * pz) * inv
    if u < -1e-12 or u > 1.0 + 1e-12:
        return math.inf, 0.0, 0.0, 1.0
    qx, qy, qz = sy * e1z - sz * e1y, sz * e1x - sx * e1z, sx * e1y - sy * e1x
    v = (dx * qx + dy * qy + dz * qz) * inv
    if v < -1e-12 or u + v > 1.0 + 1e-12:
        return math.inf, 0.0, 0.0, 1.0
    t = (e2x * qx + e2y * qy + e2z * qz) * inv
    if t <= 0.0:
        return math.inf, 0.0, 0.0, 1.0
    nx, ny, nz = e1y * e2z - e1z * e2y, e1z * e2x - e1x * e2z, e1x * e2y - e1y * e2x
    norm = math.sqrt(nx * nx + ny * ny + nz * nz)
    if nz < 0.0:
        norm = -norm
    return t, nx / norm, ny / norm, nz / norm


@njit(cache=True, nogil=True)
def _cast(rays, t, normals, faces, face_base, params, shape, adr, heights):
    for r in range(rays.shape[0]):
        ox, oy, oz = float(rays[r, 0]), float(rays[r, 1]), float(rays[r, 2])
        dx, dy, dz = float(rays[r, 3]), float(rays[r, 4]), float(rays[r, 5])
        if dz >= 0.0:
            continue  # from above the floor only a descending ray can meet it
        best = float(t[r])
        for k in range(params.shape[0]):
            x0, y0, cx, cy, z0, zmin, zmax = params[k]
            nrow, ncol = shape[k, 0], shape[k, 1]
            # the ray's stretch inside the field's height band and rectangle
            t0 = max((zmax - oz) / dz, 0.0)
            t1 = min((zmin - oz) / dz, best)
            x1, y1 = x0 + cx * (ncol - 1), y0 + cy * (nrow - 1)
            if dx != 0.0:
                a, b = (x0 - ox) / dx, (x1 - ox) / dx
                t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
            elif ox < x0 or ox > x1:
                continue
            if dy != 0.0:
                a, b = (y0 - oy) / dy, (y1 - oy) / dy
                t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
            elif oy < y0 or oy > y1:
                continue
            if t1 < t0:
                continue
            # walk the cells from t0 to t1 (2-D DDA)
            u = (ox + t0 * dx - x0) / cx
            v = (oy + t0 * dy - y0) / cy
            j = min(max(int(math.floor(u)), 0), ncol - 2)
            i = min(max(int(math.floor(v)), 0), nrow - 2)
            step_j = 1 if dx > 0 else -1
            step_i = 1 if dy > 0 else -1
            next_x = x0 + (j + (1 if dx > 0 else 0)) * cx
            next_y = y0 + (i + (1 if dy > 0 else 0)) * cy
            tx = (next_x - ox) / dx if dx != 0.0 else math.inf
            ty = (next_y - oy) / dy if dy != 0.0 else math.inf
            ddx = cx / abs(dx) if dx != 0.0 else math.inf
            ddy = cy / abs(dy) if dy != 0.0 else math.inf
            base = adr[k]
            while True:
                ax, ay = x0 + j * cx, y0 + i * cy
                h00 = z0 + heights[base + i * ncol + j]
                h01 = z0 + heights[base + i * ncol + j + 1]
                h10 = z0 + heights[base + (i + 1) * ncol + j]
                h11 = z0 + heights[base + (i + 1) * ncol + j + 1]
                t_cell = min(tx, ty)
                # descending, the ray is lowest where it leaves the cell: above all four
                # corners there, it passes over the cell
                low = oz + dz * min(t_cell, t1)
                above = low > max(max(h00, h01), max(h10, h11))
                # the two triangles (0,0)-(0,1)-(1,1) and (0,0)-(1,1)-(1,0), as MuJoCo splits
                for tri in range(0 if above else 2):
                    if tri == 0:
                        hit = _triangle(
                            ox, oy, oz, dx, dy, dz, ax, ay, h00, ax + cx, ay, h01,
                            ax + cx, ay + cy, h11,
                        )  # fmt: skip
                    else:
                        hit = _triangle(
                            ox, oy, oz, dx, dy, dz, ax, ay, h00, ax + cx, ay + cy, h11,
                            ax, ay + cy, h10,
                        )  # fmt: skip
                    if hit[0] < best:
                        best = hit[0]
                        t[r] = best
                        normals[r, 0], normals[r, 1], normals[r, 2] = hit[1], hit[2], hit[3]
                        faces[r] = face_base + k
                if t_cell > t1 or t_cell >= best:
                    break
                if tx < ty:
                    j += step_j
                    tx += ddx
                    if j < 0 or j > ncol - 2:
                        break
                else:
                    i += step_i
                    ty += ddy
                    if i < 0 or i > nrow - 2:
                        break
