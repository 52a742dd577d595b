"""The seeded variation: each seed is another run (start pose, driver, people), the same seed is
the same run bit for bit, and ``variation="none"`` is the fixed run (test_golden.py pins its
hashes). The unit's draws and the sensor noise are the seed's with or without variation."""

import itertools
import math

import gymnasium as gym
import numpy as np
import pytest
from test_golden import slam_rollout_hash  # tests/envs/ is on the path when pytest runs

from slamgym.agents import RouteFollower
from slamgym.envs.collision import RobotFootprint
from slamgym.envs.free_space import scenario_free_space
from slamgym.envs.scenarios import SCENARIOS, get_scenario
from slamgym.envs.slam_env import SlamEnv
from slamgym.envs.variation import (
    NOMINAL_ACCEL,
    NOMINAL_ANGULAR_ACCEL,
    DriveParams,
    Variation,
    draw_episode,
    start_pose,
)

SEEDED = Variation.seeded()
DISTANCE_M = 10.0  # the lap-time test's fixed distance along the route


def _time_to(scenario: str, seed: int, distance_m: float, **kw) -> tuple[np.ndarray, float]:
    """The ground-truth start pose and the time (s, interpolated within the step) at which the
    RouteFollower's robot has made ``distance_m`` of route progress."""
    env = gym.make(f"slamgym/{scenario}-v0", laps=0.05, disable_env_checker=True, **kw)
    obs, info = env.reset(seed=seed)
    start = info["ground_truth"]["pose"].copy()
    driver = RouteFollower(env.unwrapped)
    t0, p0 = 0.0, info["route_progress_m"]
    try:
        while True:
            obs, _, term, trunc, info = env.step(driver.act(obs, info))
            t1, p1 = info["time"], info["route_progress_m"]
            if p1 >= distance_m:
                return start, t0 + (t1 - t0) * (distance_m - p0) / (p1 - p0)
            assert not (term or trunc), f"seed {seed}: the episode ended at {p1:.1f} m"
            t0, p0 = t1, p1
    finally:
        env.close()


def test_five_seeds_of_static_are_five_runs():
    runs = [_time_to("Static", seed, DISTANCE_M) for seed in range(5)]
    starts = np.array([T[:3, 3] for T, _ in runs])
    yaws = np.array([math.atan2(T[1, 0], T[0, 0]) for T, _ in runs])
    times = np.array([t for _, t in runs])
    gaps = np.linalg.norm(starts[:, None] - starts[None], axis=2) + np.eye(5)
    assert gaps.min() > 0.005  # five start positions, mm apart at least
    assert len(set(np.round(yaws, 6))) == 5
    assert len(set(np.round(times, 3))) == 5  # and five times to the same distance
    assert times.max() - times.min() > 0.2  # measured: 12.45-12.83 s
    fixed = [_time_to("Static", seed, DISTANCE_M, variation="none") for seed in (0, 1)]
    # the fixed run: one start pose (each seed's unit settles on its own tyres on the uneven
    # floor: a fraction of a millimetre and about a milliradian apart, against the 5 mm and
    # degrees of the seeded starts)
    (Ta, _), (Tb, _) = fixed
    assert np.linalg.norm(Ta[:3, 3] - Tb[:3, 3]) < 1e-3
    assert abs(math.atan2(Ta[1, 0], Ta[0, 0]) - math.atan2(Tb[1, 0], Tb[0, 0])) < 3e-3
    # and one time, but for the units' tyres (measured: 12.93-12.98 s over seeds 0-4)
    assert fixed[0][1] == pytest.approx(fixed[1][1], abs=0.05)


def test_the_same_seed_twice_is_the_same_run_bit_for_bit():
    kw = {"profile": "realistic", "variation": "seeded"}
    a = slam_rollout_hash("Dynamic", 100, seed=5, **kw)
    assert a == slam_rollout_hash("Dynamic", 100, seed=5, **kw)
    assert a != slam_rollout_hash("Dynamic", 100, seed=6, **kw)
    assert a != slam_rollout_hash("Dynamic", 100, seed=5, profile="realistic", variation="none")


def test_none_is_the_route_start_and_the_nominal_driver_and_walks():
    env = SlamEnv("Dynamic", variation="none", profile="ideal")
    _, info = env.reset(seed=4)
    route = np.asarray(env.route, dtype=float)
    T = info["ground_truth"]["pose"]
    assert np.linalg.norm(T[:2, 3] - route[0]) < 0.02
    heading = (route[1] - route[0]) / np.linalg.norm(route[1] - route[0])
    assert np.dot(T[:2, 0], heading) > 0.999
    spec = get_scenario("Dynamic")
    assert env.drive_params == DriveParams(spec.cruise_speed, NOMINAL_ACCEL, NOMINAL_ANGULAR_ACCEL)
    draws = env.episode_draws
    assert draws.walker_phase_m == tuple(p.phase_m for p in spec.pedestrians)
    assert draws.walker_speed == tuple(p.speed for p in spec.pedestrians)
    env.close()


def test_variation_shifts_neither_the_unit_nor_the_noise():
    seeded, fixed = SlamEnv("Static"), SlamEnv("Static", variation="none")
    seeded.reset(seed=9)
    fixed.reset(seed=9)
    assert seeded.unit == fixed.unit  # the same robot unit
    assert seeded.episode_draws.start_offset != (0.0, 0.0, 0.0)  # on another start
    # the noise stream is where the fixed run's is, reset's sensor draws made
    assert seeded.np_random.bit_generator.state == fixed.np_random.bit_generator.state
    seeded.close()
    fixed.close()


def test_navigate_varies_the_people_but_not_its_task():
    def reset(variation):
        env = gym.make("slamgym/NavigateDynamic-v0", variation=variation)
        _, info = env.reset(seed=3)
        people = env.unwrapped.sim.pedestrians.poses(0.0)[0]
        start = info["ground_truth"]["pose"][:2, 3].copy()
        env.close()
        return start, info["goal"], people

    (sa, ga, pa), (sb, gb, pb) = reset("seeded"), reset("none")
    np.testing.assert_array_equal(sa, sb)
    np.testing.assert_array_equal(ga, gb)
    assert np.linalg.norm(pa - pb, axis=1).min() > 0.01


def test_the_driver_reads_the_episode_and_given_values_win():
    env = SlamEnv("Static", profile="ideal")
    env.reset(seed=1)
    drive = env.drive_params
    follower = RouteFollower(env)
    assert (follower.cruise, follower.max_accel, follower.max_angular_accel) == (
        drive.cruise_speed, drive.max_accel, drive.max_angular_accel,
    )  # fmt: skip
    assert drive != DriveParams.nominal(0.8)
    assert RouteFollower(env, cruise_speed=0.5, max_accel=0.7).cruise == 0.5
    env.reset(seed=2)
    follower.reset()
    assert follower.cruise == env.drive_params.cruise_speed != drive.cruise_speed
    env.close()


def test_draws_stay_in_their_bands():
    spec = get_scenario("Dynamic")
    walks = tuple((p.phase_m, p.speed, 20.0) for p in spec.pedestrians)
    nominal = DriveParams.nominal(spec.cruise_speed)
    for seed in range(200):
        d = draw_episode(SEEDED, spec.cruise_speed, walks, np.random.default_rng(seed))
        along, across, yaw = d.start_offset
        assert 0 <= along <= SEEDED.start_along_m and abs(across) <= SEEDED.start_across_m
        assert abs(math.degrees(yaw)) <= SEEDED.start_yaw_deg
        for value, base, (lo, hi) in (
            (d.drive.cruise_speed, nominal.cruise_speed, SEEDED.cruise_scale),
            (d.drive.max_accel, nominal.max_accel, SEEDED.accel_scale),
            (d.drive.max_angular_accel, nominal.max_angular_accel, SEEDED.angular_accel_scale),
        ):
            assert lo * base <= value <= hi * base
        lo, hi = SEEDED.walking_speed_scale
        assert all(lo * 0.8 <= s <= hi * 0.8 for s in d.walker_speed)
        assert all(0 <= p < 20.0 for p in d.walker_phase_m)


@pytest.mark.parametrize("scenario", list(SCENARIOS))
def test_every_start_in_the_band_is_on_the_first_segment_and_clear(scenario):
    """The band's corners (nearest and farthest along, either side, turned either way): on the
    first segment, and the robot's bounding circle 0.5 m clear of every obstacle."""
    spec = get_scenario(scenario)
    env = SlamEnv(scenario, profile="ideal")
    footprint = RobotFootprint(env.model, env.sim.base_body)
    env.close()
    clearance = scenario_free_space(spec.scene, 0.0)
    a, b = np.asarray(spec.route[0], float), np.asarray(spec.route[1], float)
    v = SEEDED
    for along, across, yaw_deg in itertools.product(
        (0.0, v.start_along_m), (-v.start_across_m, v.start_across_m),
        (-v.start_yaw_deg, v.start_yaw_deg),
    ):  # fmt: skip
        x, y, yaw = start_pose(spec.route, (along, across, math.radians(yaw_deg)))
        t = np.dot([x, y] - a, b - a) / np.dot(b - a, b - a)
        assert 0.0 <= t <= 1.0
        c, s = math.cos(yaw), math.sin(yaw)
        centre = np.array([x, y]) + np.array([[c, -s], [s, c]]) @ footprint.centre
        assert clearance.clearance_at(centre)[0] > footprint.radius + 0.5


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"start_along_m": 2.0}, "start_along_m = 2.0"),
        ({"start_yaw_deg": -1}, "start_yaw_deg = -1"),
        ({"start_across_m": math.nan}, "start_across_m = nan"),
        ({"cruise_scale": (1.1, 0.9)}, r"cruise_scale = \(1.1, 0.9\)"),
        ({"walking_speed_scale": (0.2, 1.0)}, "walking_speed_scale"),
        ({"accel_scale": 1.0}, "accel_scale = 1.0"),
        ({"walking_phase": "yes"}, "walking_phase = 'yes'"),
    ],
)
def test_bad_bands_name_themselves(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Variation(**kwargs)


def test_a_bad_variation_names_itself():
    with pytest.raises(ValueError, match="variation = 'random'"):
        gym.make("slamgym/Static-v0", variation="random")
    with pytest.raises(ValueError, match="variation = 'random'"):
        gym.make("slamgym/Navigate-v0", variation="random")
