"""Plane geometry of routes: polyline length, resampling, clearance from the hall's static boxes.

Used by the scenario tests and ``benchmarks/route_report.py`` to prove that every route is
drivable: one lap is as long as the seed's Table 3.2 says, and the robot's path keeps away from
every static obstacle. Clearance is measured in the XY plane, from the route's centre line to
the footprint of each static box (the convex hull of its 8 corners projected on the floor), so
tilted ramp slabs and yawed boxes are handled exactly. Boxes whose top is below ``min_top``
(floor patches such as the slippery zone) are not obstacles; geoms the route drives over (the
ramps, named by ``spec.extra["drive_over_prefix"]``) are ignored on that scenario.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

#: boxes with a lower top are floor patches (the slippery zone), not obstacles (m)
MIN_TOP = 0.05
#: boxes with a higher bottom are overhead (ceiling, roof beams, lintels): the robot, about
#: 1.0 m tall with its LiDAR, passes under them (m)
MAX_BOTTOM = 1.2
#: metres driven towards an attempt waypoint, each way (see :func:`lap_length`): 3 m from the
#: approach waypoint to the ramp's foot plus the ~0.6 m the robot gets up a 30 deg slope
DEFAULT_ATTEMPT_SPUR_M = 3.6


class RouteGeometryError(ValueError):
    """A route or a footprint query that cannot be evaluated (too few points, bad step)."""


def as_points(points: Iterable[Sequence[float]]) -> np.ndarray:
    """(N, 2) float array of a polyline; raises RouteGeometryError for fewer than 2 points."""
    pts = np.asarray(list(points), dtype=float).reshape(-1, 2)
    if len(pts) < 2:
        raise RouteGeometryError(f"a polyline needs >= 2 points, got {len(pts)}")
    return pts


def segment_lengths(points, closed: bool = True) -> np.ndarray:
    pts = as_points(points)
    nxt = np.roll(pts, -1, axis=0) if closed else pts[1:]
    return np.linalg.norm(nxt - (pts if closed else pts[:-1]), axis=1)


def polyline_length(points, closed: bool = True) -> float:
    """Length of the polyline; ``closed`` adds the segment from the last point back to the first."""
    return float(segment_lengths(points, closed).sum())


def resample(points, step: float = 0.1, closed: bool = True) -> np.ndarray:
    """Points every ``step`` metres along the polyline (vertices included), shape (M, 2)."""
    if not step > 0:
        raise RouteGeometryError(f"step = {step!r}; expected a positive length in metres")
    pts = as_points(points)
    ends = np.roll(pts, -1, axis=0) if closed else pts[1:]
    starts = pts if closed else pts[:-1]
    out = []
    for a, b in zip(starts, ends, strict=True):
        n = max(1, math.ceil(float(np.linalg.norm(b - a)) / step))
        t = np.arange(n)[:, None] / n
        out.append(a + (b - a) * t)
    out.append(ends[-1][None, :])
    return np.concatenate(out)


def drive_points(route, attempts: Iterable[int] = ()) -> np.ndarray:
    """The lap without its attempt waypoints: the path driven when an attempt is given up."""
    skip = set(attempts)
    return as_points([p for i, p in enumerate(route) if i not in skip])


def lap_length(
    route, attempts: Iterable[int] = (), spur_m: float = DEFAULT_ATTEMPT_SPUR_M
) -> float:
    """Metres driven in one lap.

    The closed polyline through the non-attempt waypoints, plus ``2 * spur_m`` for every attempt
    waypoint: the driver heads for it (e.g. the 30 deg ramp deck), stalls at the foot of the
    slope and reverses back to the waypoint before it. ``spur_m`` is that one-way distance.
    """
    attempts = tuple(attempts)
    return polyline_length(drive_points(route, attempts)) + 2.0 * spur_m * len(attempts)


def spec_lap_length(spec) -> float:
    """:func:`lap_length` of a ScenarioSpec (``extra["attempt_spur_m"]`` overrides the spur)."""
    spur = float(spec.extra.get("attempt_spur_m", DEFAULT_ATTEMPT_SPUR_M))
    return lap_length(spec.route, spec.attempts, spur)


# --- footprints of static boxes ----------------------------------------------------------------


@dataclass(frozen=True)
class Footprint:
    """The floor projection of one static box: a convex polygon (K, 2), counter-clockwise."""

    name: str
    geom_id: int
    polygon: np.ndarray
    top: float  # highest z of the box (m)
    bottom: float


def _convex_hull(pts: np.ndarray) -> np.ndarray:
    """Andrew's monotone chain; counter-clockwise hull without repeated points."""
    pts = np.unique(np.round(pts, 9), axis=0)
    if len(pts) <= 2:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.asarray(lower[:-1] + upper[:-1])


def box_corners(pos, size, xmat) -> np.ndarray:
    """The 8 corners (8, 3) of a box with centre ``pos``, half-sizes ``size``, rotation ``xmat``."""
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    rot = np.asarray(xmat, dtype=float).reshape(3, 3)
    return np.asarray(pos, dtype=float) + (signs * np.asarray(size, dtype=float)[:3]) @ rot.T


def static_footprints(
    model,
    min_top: float = MIN_TOP,
    ignore_prefixes: Sequence[str] = (),
    group: int = 0,
    max_bottom: float = MAX_BOTTOM,
) -> list[Footprint]:
    """Footprints of the world-body boxes in ``group`` that can stop the robot.

    A box counts when its top is at least ``min_top`` (not a floor patch) and its bottom is
    below ``max_bottom`` (not the ceiling, a roof beam or a door lintel the robot drives under).

    ``model`` is a compiled ``mujoco.MjModel`` (geom_xpos/xmat of world geoms are known at
    compile time, so no mj_forward is needed). Geoms named with one of ``ignore_prefixes`` are
    left out.
    """
    import mujoco

    out = []
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != 0 or model.geom_group[g] != group:
            continue
        if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_BOX:
            continue
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or f"geom{g}"
        if any(name.startswith(p) for p in ignore_prefixes):
            continue
        corners = box_corners(model.geom_pos[g], model.geom_size[g], _world_xmat(model, g))
        top, bottom = float(corners[:, 2].max()), float(corners[:, 2].min())
        if top < min_top or bottom > max_bottom:
            continue
        out.append(Footprint(name, g, _convex_hull(corners[:, :2]), top, bottom))
    return out


def _world_xmat(model, g: int) -> np.ndarray:
    import mujoco

    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(model.geom_quat[g], dtype=float))
    return mat.reshape(3, 3)


def point_polygon_distance(points, polygon: np.ndarray) -> np.ndarray:
    """Distance (M,) from each point to a convex counter-clockwise polygon; 0 inside it."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    a = polygon
    b = np.roll(polygon, -1, axis=0)
    ab = b - a  # (K, 2)
    ap = p[:, None, :] - a[None, :, :]  # (M, K, 2)
    t = np.clip((ap * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-18), 0.0, 1.0)
    closest = a[None] + t[..., None] * ab[None]
    d_edges = np.linalg.norm(p[:, None, :] - closest, axis=-1).min(axis=1)
    inside = ((ab[None, :, 0] * ap[..., 1] - ab[None, :, 1] * ap[..., 0]) >= 0).all(axis=1)
    return np.where(inside, 0.0, d_edges)


@dataclass(frozen=True)
class Clearance:
    """Smallest distance between a path and the obstacles, and where it happens."""

    distance: float
    obstacle: str
    point: tuple[float, float]


def clearance(points, footprints: Sequence[Footprint]) -> Clearance:
    """Minimum distance from the sampled ``points`` to any footprint."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    best = Clearance(math.inf, "", (math.nan, math.nan))
    for fp in footprints:
        d = point_polygon_distance(p, fp.polygon)
        i = int(np.argmin(d))
        if d[i] < best.distance:
            best = Clearance(float(d[i]), fp.name, (float(p[i, 0]), float(p[i, 1])))
    return best


def route_clearance(spec, model, step: float = 0.1, min_top: float = MIN_TOP) -> Clearance:
    """Clearance of a scenario's lap (attempt spur included) from the scene's static boxes.

    Geoms the route drives over (``spec.extra["drive_over_prefix"]``, the ramps) are ignored.
    """
    prefix = spec.extra.get("drive_over_prefix")
    footprints = static_footprints(model, min_top, (prefix,) if prefix else ())
    return clearance(resample(spec.route, step), footprints)


def length_inside(points, lo: Sequence[float], hi: Sequence[float], step: float = 0.05) -> float:
    """Metres of the closed polyline that lie inside the axis-aligned rectangle [lo, hi]."""
    p = resample(points, step)
    mid = 0.5 * (p[1:] + p[:-1])
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    inside = np.all((mid >= np.asarray(lo)) & (mid <= np.asarray(hi)), axis=1)
    return float(seg[inside].sum())


def segments_intersect(a, b, c, d) -> bool:
    """Do the closed segments ab and cd intersect (touching counts)?"""
    a, b, c, d = (np.asarray(v, dtype=float) for v in (a, b, c, d))

    def orient(p, q, r):
        v = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
        return 0 if abs(v) < 1e-12 else (1 if v > 0 else -1)

    def on(p, q, r):
        return (
            min(p[0], r[0]) - 1e-12 <= q[0] <= max(p[0], r[0]) + 1e-12
            and min(p[1], r[1]) - 1e-12 <= q[1] <= max(p[1], r[1]) + 1e-12
        )

    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    if o1 != o2 and o3 != o4:
        return True
    return (
        (o1 == 0 and on(a, c, b))
        or (o2 == 0 and on(a, d, b))
        or (o3 == 0 and on(c, a, d))
        or (o4 == 0 and on(c, b, d))
    )


def polylines_cross(p, q, closed: bool = True) -> int:
    """Number of segment pairs of two polylines that intersect."""

    def segments(v):
        v = as_points(v)
        return (
            list(zip(v, np.roll(v, -1, axis=0), strict=True))
            if closed
            else list(zip(v[:-1], v[1:], strict=True))
        )

    return sum(segments_intersect(a, b, c, d) for a, b in segments(p) for c, d in segments(q))
