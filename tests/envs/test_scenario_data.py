"""The scenario data is sound: scenes compile, routes are drivable and as long as Table 3.2 says,
and each scenario's perturbation is where its spec says and shaped as the seed describes."""

from __future__ import annotations

import math
import re

import mujoco
import numpy as np
import pytest

from slamgym import constants as C
from slamgym.envs import route_geometry as rg
from slamgym.envs.scenarios import SCENARIOS, get_scenario
from slamgym.paths import asset_path

HALL_HALF = (24.0, 16.0)  # inner half extents of assets/hall.xml
MIN_CLEARANCE_M = 0.8  # routes are designed for >= 1.0 m; a pure-pursuit corner cut eats some
LENGTH_TOLERANCE = 0.05


@pytest.fixture(scope="module")
def models():
    cache = {}

    def get(name):
        if name not in cache:
            spec = get_scenario(name)
            cache[name] = mujoco.MjModel.from_xml_path(str(asset_path(spec.scene)))
        return cache[name]

    return get


def _geom_names(model):
    return [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or "" for g in range(model.ngeom)]


def _by_name(model, name):
    g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)
    assert g >= 0, f"geom {name!r} missing"
    return g


# --- every scenario -------------------------------------------------------------------------


def test_registry_order_and_names():
    assert list(SCENARIOS) == [
        "Static",
        "Dynamic",
        "Ramp15",
        "Ramp30",
        "SymmetricCorridor",
        "SlipperyZone",
    ]
    for name, spec in SCENARIOS.items():
        assert spec.name == name
        assert get_scenario(name.lower()) is spec
        assert get_scenario(name.upper()) is spec
        assert get_scenario(f"slamgym/{name}-v0") is spec
        assert get_scenario(spec.env_id.lower()) is spec


def test_get_scenario_rejects_unknown_names():
    with pytest.raises(ValueError, match=r"'Ramp45'.*Static, Dynamic, Ramp15"):
        get_scenario("Ramp45")


def test_scene_compiles_and_statics_are_boxes(scenario, models):
    model = models(scenario)
    assert model.opt.timestep == pytest.approx(C.PHYSICS_TIMESTEP)
    names = _geom_names(model)
    n_static = 0
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != 0:
            continue
        n_static += 1
        # the LiDAR's Embree caster meshes world geoms exactly: boxes and the floor plane only
        assert model.geom_group[g] == C.GROUP_STATIC, names[g]
        assert model.geom_priority[g] >= 1, names[g]
        if names[g] == "floor":
            assert model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE
            assert np.all(model.geom_size[g][:2] >= HALL_HALF), "the floor must cover the hall"
        else:
            assert model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX, names[g]
    assert 150 <= n_static <= 320, n_static
    assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, C.BASE_BODY) >= 0


def test_route_is_a_drivable_closed_polyline(scenario):
    spec = SCENARIOS[scenario]
    route = np.asarray(spec.route)
    assert route.ndim == 2 and route.shape[1] == 2 and len(route) >= 4
    assert np.all(np.abs(route) < HALL_HALF), "every waypoint inside the hall"
    seg = np.linalg.norm(np.roll(route, -1, axis=0) - route, axis=1)
    # the follower takes a waypoint as reached within 1 m: legs must be clearly longer
    assert seg.min() >= 2.5, f"shortest leg {seg.min():.2f} m"
    assert all(0 < i < len(route) for i in spec.attempts)


def test_route_clears_static_obstacles(scenario, models):
    spec = SCENARIOS[scenario]
    c = rg.route_clearance(spec, models(scenario), step=0.1)
    assert c.distance >= MIN_CLEARANCE_M, f"{c.distance:.2f} m from {c.obstacle} at {c.point}"


def test_lap_length_matches_table_3_2(scenario):
    spec = SCENARIOS[scenario]
    lap = rg.spec_lap_length(spec)
    half = spec.table_distance_m / 2
    assert abs(lap / half - 1.0) <= LENGTH_TOLERANCE, f"lap {lap:.1f} m vs {half:.1f} m"
    # and the duration implied by the table's average speed is consistent too
    assert 0.6 < spec.table_distance_m / spec.table_duration_s < 0.9


# --- route geometry ---------------------------------------------------------------------------


def test_route_geometry_basics():
    square = [(0, 0), (2, 0), (2, 2), (0, 2)]
    assert rg.polyline_length(square) == pytest.approx(8.0)
    assert rg.polyline_length(square, closed=False) == pytest.approx(6.0)
    pts = rg.resample(square, 0.1)
    assert len(pts) == 81 and np.allclose(pts[0], pts[-1])
    assert np.max(np.linalg.norm(np.diff(pts, axis=0), axis=1)) <= 0.1 + 1e-12
    poly = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    d = rg.point_polygon_distance([(0.5, 0.5), (2.0, 0.5), (2.0, 2.0)], poly)
    assert np.allclose(d, [0.0, 1.0, math.sqrt(2.0)])
    assert rg.lap_length(square + [(1, 1)], attempts=(4,), spur_m=1.5) == pytest.approx(11.0)
    assert rg.polylines_cross(square, [(1, -1), (1, 1)], closed=False) == 1
    assert rg.length_inside(square, (-1, -1), (3, 0.5)) == pytest.approx(3.0, abs=0.06)
    with pytest.raises(rg.RouteGeometryError):
        rg.resample(square, 0.0)


def test_tilted_box_footprint_is_exact():
    model = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><geom name="b" type="box" size="1 0.5 0.1" euler="0 -30 0"/>'
        "</worldbody></mujoco>"
    )
    (fp,) = rg.static_footprints(model, min_top=-1.0)
    xs, ys = fp.polygon[:, 0], fp.polygon[:, 1]
    half_x = math.cos(math.radians(30)) + 0.1 * math.sin(math.radians(30))
    assert xs.max() == pytest.approx(half_x) and ys.max() == pytest.approx(0.5)


# --- Dynamic ------------------------------------------------------------------------------------


def test_pedestrians_cross_the_route_and_have_bodies(models):
    spec = SCENARIOS["Dynamic"]
    model = models("Dynamic")
    assert len(spec.pedestrians) == 3
    assert model.nmocap == 3
    statics = rg.static_footprints(model)
    for i, loop in enumerate(spec.pedestrians):
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"{C.PEDESTRIAN_PREFIX}{i}")
        assert body >= 0 and model.body_mocapid[body] >= 0
        geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == body]
        assert geoms and all(model.geom_group[g] == C.GROUP_DYNAMIC for g in geoms)
        assert all(model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0 for g in geoms)
        assert loop.speed == pytest.approx(0.8)
        assert rg.polylines_cross(loop.waypoints, spec.route) >= 2, f"loop {i} misses the route"
        # people walk around the furniture, not through it (body radius 0.2 m)
        c = rg.clearance(rg.resample(loop.waypoints, 0.1), statics)
        assert c.distance >= 0.3, f"pedestrian {i} walks {c.distance:.2f} m from {c.obstacle}"
    tops = [
        model.geom_pos[g][2] + model.geom_size[g][0]
        for g in range(model.ngeom)
        if model.geom_bodyid[g] != 0
        and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE
        and _geom_names(model)[g].startswith(C.PEDESTRIAN_PREFIX)
    ]
    assert tops and all(1.6 <= t <= 1.9 for t in tops), "a person is ~1.75 m tall"


def test_only_dynamic_has_pedestrians(scenario, models):
    spec = SCENARIOS[scenario]
    assert models(scenario).nmocap == len(spec.pedestrians)


# --- ramps ----------------------------------------------------------------------------------------


def _surface_profile(model, xs, y):
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    geomid = np.zeros(1, np.int32)
    groups = np.array([1, 0, 0, 0, 0, 0], np.uint8)  # static geoms only
    z = []
    for x in xs:
        dist = mujoco.mj_ray(
            model, data, np.array([x, y, 3.0]), np.array([0, 0, -1.0]), groups, 1, -1, geomid
        )
        z.append(3.0 - dist)
    return np.array(z)


@pytest.mark.parametrize("name", ["Ramp15", "Ramp30"])
def test_ramp_surface_is_continuous_and_where_the_spec_says(name, models):
    spec = SCENARIOS[name]
    e = spec.extra
    model = models(name)
    theta = math.radians(e["ramp_slope_deg"])
    h = e["deck_height"]
    assert e["ramp_heading_deg"] == 0.0
    x0, x3 = e["foot_x"], e["far_foot_x"]
    assert e["deck_x_range"][0] - x0 == pytest.approx(h / math.tan(theta))
    for dy in (-0.45 * e["ramp_width"], 0.0, 0.45 * e["ramp_width"]):
        y = e["ramp_axis_start"][1] + dy
        xs = np.arange(x0 - 1.0, x3 + 1.0, 0.01)
        z = _surface_profile(model, xs, y)
        ideal = np.clip(np.minimum((xs - x0), (x3 - xs)) * math.tan(theta), 0.0, h)
        assert np.abs(z - ideal).max() < 1e-4, "ramp top must follow foot -> slope -> deck"
        # no step anywhere: successive samples differ by at most the slope's rise
        assert np.abs(np.diff(z)).max() <= 0.01 * math.tan(theta) + 1e-4
    for g in e["ramp_geoms"]:
        gid = _by_name(model, g)
        assert model.geom_friction[gid][0] == pytest.approx(e["ramp_friction"])
        assert model.geom_priority[gid] == 1 and model.geom_group[gid] == C.GROUP_STATIC


def test_ramp15_route_drives_over_the_ramp_once():
    spec = SCENARIOS["Ramp15"]
    e = spec.extra
    y = e["ramp_axis_start"][1]
    half_w = e["ramp_width"] / 2
    over = rg.length_inside(
        spec.route, (e["foot_x"] - 0.01, y - half_w), (e["far_foot_x"], y + half_w)
    )
    assert over == pytest.approx(e["far_foot_x"] - e["foot_x"], abs=0.1)
    # on the axis, with a straight run-up of at least 5 m before the foot
    route = np.asarray(spec.route)
    k = next(
        i for i in range(len(route)) if route[i][0] < e["foot_x"] < route[(i + 1) % len(route)][0]
    )
    a, b = route[k], route[(k + 1) % len(route)]
    assert a[1] == pytest.approx(y) and b[1] == pytest.approx(y)
    assert e["foot_x"] - a[0] >= 5.0 and b[0] - e["far_foot_x"] >= 3.0


def test_ramp30_attempt_layout(models):
    spec = SCENARIOS["Ramp30"]
    e = spec.extra
    route = np.asarray(spec.route)
    (k,) = spec.attempts
    attempt, approach, after = route[k], route[k - 1], route[k + 1]
    y = e["ramp_axis_start"][1]
    assert e["deck_x_range"][0] <= attempt[0] <= e["deck_x_range"][1] and attempt[1] == y
    assert approach[1] == y and e["foot_x"] - approach[0] == pytest.approx(3.0, abs=0.5)
    assert e["approach_waypoint"] == k - 1
    # the detour (the lap without the attempt) keeps clear of the ramp itself
    ramp = [f for f in rg.static_footprints(models("Ramp30")) if f.name.startswith("ramp_")]
    assert len(ramp) == 3
    detour = rg.drive_points(spec.route, spec.attempts)
    c = rg.clearance(rg.resample(detour, 0.1), ramp)
    assert c.distance >= 1.0, f"detour passes {c.distance:.2f} m from {c.obstacle}"
    assert not np.allclose(after, approach)


# --- symmetric corridor ---------------------------------------------------------------------------


def test_corridor_walls_are_mirror_images(models):
    spec = SCENARIOS["SymmetricCorridor"]
    e = spec.extra
    model = models("SymmetricCorridor")
    yc = e["corridor_center_y"]
    names = [n for n in _geom_names(model) if n.startswith(e["corridor_geom_prefix"])]
    north = [n for n in names if re.search(r"_n(_|$)", n)]
    assert len(north) >= 1 and 2 * len(north) == len(names)
    for n in north:
        s = re.sub(r"_n(_|$)", r"_s\1", n)
        gn, gs = _by_name(model, n), _by_name(model, s)
        pn, ps = model.geom_pos[gn], model.geom_pos[gs]
        assert np.allclose([pn[0], 2 * yc - pn[1], pn[2]], ps), (n, s)
        assert np.allclose(model.geom_size[gn], model.geom_size[gs]), (n, s)
        assert np.allclose(model.geom_quat[gn], model.geom_quat[gs])
        assert model.geom_matid[gn] == model.geom_matid[gs]
    wall = _by_name(model, e["corridor_geom_prefix"] + "wall_n")
    inner = model.geom_pos[wall][1] - model.geom_size[wall][1] - yc
    assert 2 * inner == pytest.approx(e["corridor_width"])
    assert (
        2.5 <= 2 * model.geom_size[wall][2] <= 3.0 and 20.0 <= 2 * model.geom_size[wall][0] <= 25.0
    )
    x_lo, x_hi = e["corridor_x_range"]
    assert model.geom_pos[wall][0] - model.geom_size[wall][0] == pytest.approx(x_lo)
    assert model.geom_pos[wall][0] + model.geom_size[wall][0] == pytest.approx(x_hi)


def test_corridor_lap_drives_through_both_ways():
    spec = SCENARIOS["SymmetricCorridor"]
    e = spec.extra
    x_lo, x_hi = e["corridor_x_range"]
    half = e["corridor_width"] / 2
    yc = e["corridor_center_y"]
    inside = rg.length_inside(spec.route, (x_lo, yc - half), (x_hi, yc + half))
    assert inside == pytest.approx(2 * (x_hi - x_lo), abs=0.2)
    route = np.asarray(spec.route)
    legs = np.roll(route, -1, axis=0) - route
    through = [
        d[0]
        for p, d in zip(route, legs, strict=True)
        if abs(d[0]) > x_hi - x_lo and abs(p[1] - yc) < half
    ]
    assert sorted(np.sign(through)) == [-1.0, 1.0]


# --- slippery zone -------------------------------------------------------------------------------


def test_slippery_zone_matches_spec_and_is_on_the_route(models):
    spec = SCENARIOS["SlipperyZone"]
    e = spec.extra
    model = models("SlipperyZone")
    g = _by_name(model, e["zone_geom"])
    pos, size = model.geom_pos[g], model.geom_size[g]
    assert np.allclose(pos[:2] - size[:2], e["zone_min"]) and np.allclose(
        pos[:2] + size[:2], e["zone_max"]
    )
    assert model.geom_friction[g][0] == pytest.approx(e["zone_friction"])
    assert e["zone_friction"] < 0.5 < model.geom_friction[_by_name(model, "floor_west")][0]
    assert model.geom_priority[g] == 2 and model.geom_group[g] == C.GROUP_STATIC
    # flush with the tiled floor around it: no step at the zone's edge, no floor plane beneath
    tiles = [_by_name(model, f"floor_{side}") for side in ("west", "east", "south", "north")]
    for t in [g, *tiles]:
        assert model.geom_pos[t][2] + model.geom_size[t][2] == pytest.approx(0.0, abs=1e-12)
    assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "floor") == -1
    dx, dy = np.subtract(e["zone_max"], e["zone_min"])
    assert 15.0 <= dx <= 25.0 and 10.0 <= dy <= 20.0
    inside = rg.length_inside(spec.route, e["zone_min"], e["zone_max"])
    assert inside >= 15.0, f"only {inside:.1f} m of the lap on the slippery zone"
    # straights and turns inside: at least two route vertices (corners) lie in the zone
    corners = [
        p for p in spec.route if np.all(np.greater(p, e["zone_min"]) & np.less(p, e["zone_max"]))
    ]
    assert len(corners) >= 2
