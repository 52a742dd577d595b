"""Scenario conditions (env keywords) change the scene as they say, measured in the compiled
MuJoCo model and the specs; the scenarios' own values change nothing; bad values are errors."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from slamgym import constants as C
from slamgym.envs import route_geometry as rg
from slamgym.envs.conditions import CONDITIONS, check_conditions, scenario_value
from slamgym.envs.scenarios import get_scenario
from slamgym.envs.scenarios.ramp_geometry import slabs
from slamgym.envs.sim import HallSim
from slamgym.realism import realism_profile


def _geom(model, name):
    g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)
    assert g >= 0, name
    return g


def _surface(model, xs, y):
    """Height (m) of the static surface under (x, y) for each x, by casting straight down."""
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    hit = np.zeros(1, np.int32)
    groups = np.array([1, 0, 0, 0, 0, 0], np.uint8)
    down = np.array([0.0, 0.0, -1.0])
    return np.array(
        [
            3.0 - mujoco.mj_ray(model, data, np.array([x, y, 3.0]), down, groups, 1, -1, hit)
            for x in xs
        ]
    )


@pytest.mark.parametrize(
    ("scenario", "angle"), [("Ramp30", 5.0), ("Ramp30", 22.5), ("Ramp15", 40.0)]
)
def test_ramp_angle_is_the_slope_of_the_model(scenario, angle):
    sim = HallSim(scenario, conditions={"ramp_angle": angle})
    e = sim.scenario.extra
    assert sim.conditions == {"ramp_angle": angle} and e["ramp_slope_deg"] == angle
    x0, x3, h = e["foot_x"], e["far_foot_x"], e["deck_height"]
    assert x0 == pytest.approx(-1.5 - h / math.tan(math.radians(angle)))
    xs = np.arange(x0 - 0.5, x3 + 0.5, 0.005)
    z = _surface(sim.model, xs, e["ramp_axis_start"][1] + 0.3)
    up = (xs > x0 + 0.02) & (xs < e["deck_x_range"][0] - 0.02)
    slope = np.degrees(np.arctan(np.polyfit(xs[up], z[up], 1)[0]))
    assert slope == pytest.approx(angle, abs=0.01)  # the pitch a wheel on it has
    down = (xs > e["deck_x_range"][1] + 0.02) & (xs < x3 - 0.02)
    assert -np.degrees(np.arctan(np.polyfit(xs[down], z[down], 1)[0])) == pytest.approx(
        angle, abs=0.01
    )
    ideal = np.clip(np.minimum(xs - x0, x3 - xs) * math.tan(math.radians(angle)), 0.0, h)
    assert np.abs(z - ideal).max() < 1e-4  # floor, slope, deck, slope, floor: no step, no gap
    sim.close()


def test_ramp_geometry_reproduces_the_scene_files():
    for scenario, angle in (("Ramp15", 15.0), ("Ramp30", 30.0)):
        model = HallSim(scenario).model  # the scene file, as registered
        for name, (pos, size, euler) in slabs(angle).items():
            g = _geom(model, name)
            assert np.allclose(model.geom_pos[g], pos, atol=1e-6), name
            assert np.allclose(model.geom_size[g], size, atol=1e-6), name
            quat = np.zeros(4)
            mujoco.mju_euler2Quat(quat, np.radians(euler), "xyz")
            assert np.allclose(model.geom_quat[g], quat, atol=1e-9), name


@pytest.mark.parametrize("angle", [5.0, 10.0, 20.0, 25.0, 35.0, 40.0])
def test_ramp_routes_stay_drivable_at_every_angle(angle):
    for scenario in ("Ramp15", "Ramp30"):
        sim = HallSim(scenario, conditions={"ramp_angle": angle})
        spec, e = sim.scenario, sim.scenario.extra
        route = np.asarray(spec.route)
        legs = np.linalg.norm(np.roll(route, -1, axis=0) - route, axis=1)
        assert legs.min() >= 2.5, f"{scenario} {angle}: a {legs.min():.2f} m leg"
        c = rg.route_clearance(spec, sim.model)
        assert c.distance >= 0.8, f"{scenario} {angle}: {c.distance:.2f} m from {c.obstacle}"
        ramp = [f for f in rg.static_footprints(sim.model) if f.name.startswith("ramp_")]
        y, half_w = e["ramp_axis_start"][1], e["ramp_width"] / 2
        if scenario == "Ramp15":  # straight over, once
            over = rg.length_inside(
                spec.route, (e["foot_x"] - 0.01, y - half_w), (e["far_foot_x"], y + half_w)
            )
            assert over == pytest.approx(e["far_foot_x"] - e["foot_x"], abs=0.1)
        else:  # the attempt on the axis, the detour 1 m or more off the ramp
            (k,) = spec.attempts
            assert route[k - 1][1] == y and e["foot_x"] - route[k - 1][0] == pytest.approx(3.0)
            detour = rg.drive_points(spec.route, spec.attempts)
            assert rg.clearance(rg.resample(detour, 0.1), ramp).distance >= 1.0
            # made it: from the deck straight down the axis to the waypoint after the detour
            after = route[max(spec.detours) + 1]
            assert after[1] == y and after[0] - e["far_foot_x"] == pytest.approx(4.047, abs=1e-3)
        sim.close()


def test_zone_friction_is_the_models_on_flat_and_uneven_floors():
    for floor in (None, realism_profile("realistic").floor):
        sim = HallSim("SlipperyZone", floor=floor, conditions={"zone_friction": 0.45})
        g = _geom(sim.model, "slippery_zone")
        assert sim.model.geom_friction[g][0] == 0.45
        assert sim.model.geom_priority[g] == 2  # still decides its contacts
        assert sim.scenario.extra["zone_friction"] == 0.45
        assert sim.model.geom_friction[_geom(sim.model, "floor_west")][0] == pytest.approx(0.9)
        sim.close()


@pytest.mark.parametrize("count", [0, 1, 8])
def test_pedestrian_count_is_the_models(count):
    sim = HallSim("Dynamic", conditions={"pedestrians": count, "pedestrian_speed": 1.3})
    assert sim.model.nmocap == count == len(sim.pedestrians) == len(sim.ped_mocap_ids)
    assert all(speed == 1.3 for _, speed, _ in sim.pedestrians.nominal_walks)
    statics = rg.static_footprints(sim.model)
    for i, loop in enumerate(sim.scenario.pedestrians):
        assert rg.polylines_cross(loop.waypoints, sim.scenario.route) >= 2, f"walker {i}"
        c = rg.clearance(rg.resample(loop.waypoints, 0.1), statics)
        assert c.distance >= 0.3, f"walker {i} walks {c.distance:.2f} m from {c.obstacle}"
        body = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_BODY, f"{C.PEDESTRIAN_PREFIX}{i}")
        geoms = [g for g in range(sim.model.ngeom) if sim.model.geom_bodyid[g] == body]
        assert len(geoms) == 2 and all(sim.model.geom_group[g] == C.GROUP_DYNAMIC for g in geoms)
    sim.close()


def test_pedestrian_speed_is_what_the_walkers_walk():
    import gymnasium as gym

    env = gym.make("slamgym/Dynamic-v0", pedestrian_speed=1.6, variation="none", profile="ideal")
    env.reset(seed=0)
    p = env.unwrapped.pedestrians
    a, _ = p.poses(10.0)
    b, _ = p.poses(10.5)
    assert np.linalg.norm(b - a, axis=1) == pytest.approx(np.full(3, 0.8), abs=1e-9)  # 1.6 m/s
    env.close()


@pytest.mark.parametrize("length", [5.0, 30.0])
def test_corridor_length_is_the_walls(length):
    sim = HallSim("SymmetricCorridor", conditions={"corridor_length": length})
    m, e = sim.model, sim.scenario.extra
    assert e["corridor_x_range"] == (-length / 2, length / 2)
    for side in ("n", "s"):
        g = _geom(m, f"corridor_wall_{side}")
        assert m.geom_pos[g][0] - m.geom_size[g][0] == -length / 2
        assert m.geom_pos[g][0] + m.geom_size[g][0] == length / 2
        xs = [m.geom_pos[_geom(m, f"corridor_buttress_{side}_{i}")][0] for i in range(5)]
        assert xs[0] - 0.15 == pytest.approx(-length / 2) and xs[-1] + 0.15 == pytest.approx(
            length / 2
        )
        assert np.all(np.diff(xs) > 0.3)  # apart, in order
    inside = rg.length_inside(sim.scenario.route, (-length / 2, -1.7), (length / 2, 1.7))
    assert inside == pytest.approx(2 * length, abs=0.2)  # both ways through
    c = rg.route_clearance(sim.scenario, m)
    assert c.distance >= 0.8, f"{c.distance:.2f} m from {c.obstacle}"
    sim.close()


def test_own_values_change_nothing():
    for name, cond in CONDITIONS.items():
        for scenario in cond.scenarios:
            own = scenario_value(scenario, name)
            assert check_conditions(scenario, {name: own}) == {}
            assert check_conditions(scenario, {name: None}) == {}
    for scenario, values in (
        ("Ramp30", {"ramp_angle": 30}),
        ("SlipperyZone", {"zone_friction": 0.08}),
    ):
        a, b = HallSim(scenario).model, HallSim(scenario, conditions=values).model
        assert np.array_equal(a.geom_pos, b.geom_pos) and np.array_equal(
            a.geom_friction, b.geom_friction
        )
        assert HallSim(scenario, conditions=values).scenario is get_scenario(scenario)


@pytest.mark.parametrize(
    ("scenario", "values", "match"),
    [
        (
            "Ramp30",
            {"ramp_angle": 4.9},
            r"ramp_angle = 4.9 deg is out of range; expected \[5, 40\] deg",
        ),
        ("Ramp30", {"ramp_angle": "30"}, r"ramp_angle = '30'; expected a number"),
        ("Ramp30", {"ramp_angle": math.nan}, r"ramp_angle = nan"),
        ("Dynamic", {"pedestrians": 2.0}, r"pedestrians = 2.0; expected an integer in \[0, 8\]"),
        ("Dynamic", {"pedestrians": True}, r"pedestrians = True"),
        ("Dynamic", {"pedestrians": 9}, r"pedestrians = 9 people is out of range"),
        ("Dynamic", {"pedestrian_speed": 0.0}, r"pedestrian_speed = 0.0 m/s is out of range"),
        ("SlipperyZone", {"zone_friction": -0.1}, r"zone_friction = -0.1"),
        ("SymmetricCorridor", {"corridor_length": 31}, r"corridor_length = 31 m is out of range"),
        (
            "Static",
            {"ramp_angle": 20},
            r"ramp_angle = 20 does not apply to scenario Static.*Ramp15, Ramp30",
        ),
        ("Static", {"slope": 20}, r"unknown scenario condition 'slope'; known: pedestrians"),
    ],
)
def test_bad_conditions_are_clear_errors(scenario, values, match):
    with pytest.raises(ValueError, match=match):
        check_conditions(scenario, values)


def test_navigate_draws_goals_in_the_changed_scene():
    import gymnasium as gym

    where_the_wall_was = (10.0, 1.8)  # the 25 m corridor's north wall; a 5 m one ends at x = 2.5
    spaces = {}
    for length in (None, 5.0):
        env = gym.make("slamgym/Navigate-v0", scenario="SymmetricCorridor", corridor_length=length)
        spaces[length] = env.unwrapped.free_space.clearance_at(np.array([where_the_wall_was]))[0]
        env.close()
    assert spaces[None] < 0.2 < spaces[5.0]
