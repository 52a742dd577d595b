"""The height-field cast (slamgym.sensors.heightfield_cast) against the loop it replaced
(d3ba3e1's, kept here as the reference): hits, normals and faces equal bit for bit on the hall's
floor, for scan-like and random rays (grazing, steep, vertical, along the grid's lines and
diagonals, from grid corners), with and without a nearer hit already found."""

import math

import mujoco
import numpy as np
import pytest
from numba import njit

from slamgym.envs.sim import HallSim
from slamgym.realism import FloorRealism
from slamgym.sensors.heightfield_cast import HeightFields
from slamgym.sensors.raycast import GROUP_STATIC


@njit(nogil=True)
def _reference_triangle(ox, oy, oz, dx, dy, dz, ax, ay, az, bx, by, bz, cx, cy, cz):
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


@njit(nogil=True)
def _reference_cast(rays, t, normals, faces, face_base, params, shape, adr, heights):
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
                        hit = _reference_triangle(
                            ox, oy, oz, dx, dy, dz, ax, ay, h00, ax + cx, ay, h01,
                            ax + cx, ay + cy, h11,
                        )  # fmt: skip
                    else:
                        hit = _reference_triangle(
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


@pytest.fixture(scope="module")
def fields():
    """The SlipperyZone hall's floor: the plane's field and the zone's tiles."""
    sim = HallSim("SlipperyZone", floor=FloorRealism(din18202_row=3))
    m = sim.model
    ids = np.flatnonzero(
        (m.geom_group == GROUP_STATIC) & (m.geom_type == mujoco.mjtGeom.mjGEOM_HFIELD)
    )
    assert len(ids) > 1
    return HeightFields(m, sim.data, ids), _raw_heights(m, ids)


def _raw_heights(m, ids):
    """The fields' elevations above their bases, as the replaced loop took them."""
    out = []
    for g in ids:
        h = int(m.geom_dataid[g])
        adr, size = int(m.hfield_adr[h]), int(m.hfield_nrow[h] * m.hfield_ncol[h])
        out.append(m.hfield_data[adr : adr + size].astype(np.float64) * m.hfield_size[h][2])
    return np.concatenate(out)


def _rays(rng, fields, n, kind):
    """``n`` rays of ``kind`` over the first field (the hall's plane)."""
    x0, y0, cx, cy, _, zmin, zmax = fields._params[0]
    nrow, ncol = fields._shape[0]
    x = rng.uniform(x0 - 1, x0 + cx * (ncol - 1) + 1, n)
    y = rng.uniform(y0 - 1, y0 + cy * (nrow - 1) + 1, n)
    if kind == "scan":  # a sensor 0.5 m up, its rings at -15 ... -1 degrees
        z = np.full(n, 0.5)
        el = np.radians(rng.choice(np.arange(-15.0, 0.0, 2.0), n))
    elif kind == "grazing":  # inside the floor's band, nearly level
        z = rng.uniform(zmin - 0.005, zmax + 0.005, n)
        el = -rng.uniform(0.0, 0.05, n)
    else:  # steep and vertical, from grid corners and lines
        z = rng.uniform(0.0, 2.0, n)
        el = -rng.uniform(0.0, math.pi / 2, n)
        el[::3] = -math.pi / 2
        x[::2] = x0 + cx * rng.integers(0, ncol, len(x[::2]))
        y[::4] = y0 + cy * rng.integers(0, nrow, len(y[::4]))
    az = rng.uniform(-math.pi, math.pi, n)
    az[::5] = rng.choice(np.arange(-4, 4) * math.pi / 4, len(az[::5]))  # grid lines, diagonals
    d = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=1)
    return np.concatenate([np.stack([x, y, z], axis=1), d], axis=1).astype(np.float32)


@pytest.mark.parametrize("kind", ["scan", "grazing", "steep"])
def test_cast_equals_the_loop_it_replaced_bit_for_bit(fields, kind):
    fields, raw = fields
    rng = np.random.default_rng(7)
    n = 200_000
    rays = _rays(rng, fields, n, kind)
    nearer = rng.random(n) < 0.3
    t_init = np.where(nearer, rng.uniform(0.0, 20.0, n), np.inf).astype(np.float32)
    out = []
    for cast in ("new", "reference"):
        t = t_init.copy()
        normals = np.full((n, 3), 7.0, np.float32)
        faces = np.full(n, -5, np.int64)
        if cast == "new":
            fields.cast(rays, t, normals, faces, 11)
        else:
            _reference_cast(
                rays, t, normals, faces, 11, fields._params, fields._shape, fields._adr, raw
            )
        out.append((t, normals, faces))
    (t, normals, faces), (t_ref, normals_ref, faces_ref) = out
    hit = np.isfinite(t) & (t < t_init)
    assert hit.sum() > n // 10  # the rays meet the floor
    assert t.tobytes() == t_ref.tobytes()
    assert normals.tobytes() == normals_ref.tobytes()
    assert faces.tobytes() == faces_ref.tobytes()
