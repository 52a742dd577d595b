"""Wheel odometry: eq. 3.1-3.2 on synthetic encoders, then in the sim (flat floor, 30 deg ramp)."""

import math

import gymnasium as gym
import numpy as np
import pytest

from slamgym import constants as C
from slamgym.agents import RouteFollower
from slamgym.evaluation.frontends import FRONTENDS, FrontendSpec, make_frontend
from slamgym.evaluation.frontends.wheel import WheelOdometry

R, B = C.WHEEL_RADIUS, C.WHEEL_BASE


def _spec() -> FrontendSpec:
    no_points = lambda ranges: (np.zeros((0, 3)), np.zeros(0), np.zeros(0, int))  # noqa: E731
    return FrontendSpec.nominal({"lidar": np.eye(4)}, no_points)


def _run(wheel_rates, dt, steps):
    """Drive with constant wheel rates (left, right rad/s); return every estimate."""
    odo = WheelOdometry()
    odo.reset(_spec())
    rates = np.asarray(wheel_rates, dtype=float)
    return [odo.update({"wheels": rates * k * dt}, k * dt) for k in range(steps + 1)]


def _yaw(T):
    return math.atan2(T[1, 0], T[0, 0])


def test_registry():
    assert {"wheel", "kiss-icp"} <= set(FRONTENDS)
    assert isinstance(make_frontend("wheel"), WheelOdometry)
    with pytest.raises(ValueError, match="kiss-icp.*wheel"):
        make_frontend("no-such-frontend")


def test_starts_at_identity_and_needs_reset():
    odo = WheelOdometry()
    with pytest.raises(RuntimeError):
        odo.update({"wheels": np.zeros(2)}, 0.0)
    odo.reset(_spec())
    np.testing.assert_array_equal(odo.update({"wheels": np.zeros(2)}, 0.0), np.eye(4))


def test_straight_line():
    w = 2.0  # rad/s on both wheels: v = r w
    poses = _run((w, w), 0.1, 100)
    np.testing.assert_allclose(poses[-1][:3, 3], [R * w * 10.0, 0.0, 0.0], atol=1e-12)
    assert _yaw(poses[-1]) == 0.0


@pytest.mark.parametrize("radius", [2.0, -3.0])  # left and right turns
def test_circle_of_known_radius(radius):
    """Wheel rates of a circle: v = omega R, v_r,l = omega (R +- b/2)."""
    omega, dt, steps = 0.5, 0.001, round(math.pi / 0.5 / 0.001)  # half a circle
    rates = (omega * (radius - B / 2) / R, omega * (radius + B / 2) / R)
    T = _run(rates, dt, steps)[-1]
    phi = omega * dt * steps
    # continuous circle: explicit Euler is off by O(R omega dt) per unit angle
    expected = [radius * math.sin(phi), radius * (1 - math.cos(phi)), 0.0]
    np.testing.assert_allclose(T[:3, 3], expected, atol=abs(radius) * omega * dt * 2)
    assert _yaw(T) == pytest.approx(phi, abs=1e-9)
    # eq. 3.2 exactly: the step k uses the heading k omega dt reached before it
    k = np.arange(steps)
    v = omega * radius
    exact = [v * dt * np.cos(k * omega * dt).sum(), v * dt * np.sin(k * omega * dt).sum()]
    np.testing.assert_allclose(T[:2, 3], exact, atol=1e-9)


def test_time_must_advance_when_wheels_turn():
    odo = WheelOdometry()
    odo.reset(_spec())
    odo.update({"wheels": np.ones(2)}, 0.1)
    with pytest.raises(ValueError, match="time"):
        odo.update({"wheels": np.full(2, 2.0)}, 0.1)


def _relative(T0, T):
    return np.linalg.inv(T0) @ T


def test_static_flat_floor_tracks_ground_truth():
    # the nominal tyres and the fixed run's driver: the model itself
    env = gym.make("slamgym/Static-v0", profile="ideal", variation="none")
    obs, info = env.reset(seed=0)
    driver = RouteFollower(env.unwrapped)
    odo = make_frontend("wheel")
    odo.reset(FrontendSpec.from_env(env))
    T0 = info["ground_truth"]["pose"]
    est = odo.update(obs, info["time"])
    distance, last = 0.0, T0[:3, 3]
    for _ in range(300):  # 30 s
        obs, _, term, trunc, info = env.step(driver.act(obs, info))
        est = odo.update(obs, info["time"])
        distance += float(np.linalg.norm(info["ground_truth"]["pose"][:3, 3] - last))
        last = info["ground_truth"]["pose"][:3, 3]
        assert not (term or trunc)
    env.close()
    truth = _relative(T0, info["ground_truth"]["pose"])
    assert distance > 15.0
    error = np.linalg.norm(est[:3, 3] - truth[:3, 3])
    assert error < 0.02 * distance
    assert abs(_yaw(est) - _yaw(truth)) < math.radians(1.0)
    np.testing.assert_array_equal(est[2, :], [0, 0, 1, 0])  # planar: z, roll, pitch stay 0


def test_ramp30_failed_climb_overshoots():
    """The wheels spin on the 30 deg ramp: the encoders count metres the robot never made."""
    env = gym.make("slamgym/Ramp30-v0")
    obs, info = env.reset(seed=0)
    driver = RouteFollower(env.unwrapped)
    odo = make_frontend("wheel")
    odo.reset(FrontendSpec.from_env(env))
    odo.update(obs, info["time"])
    T0 = info["ground_truth"]["pose"]
    track = []  # (time, estimated xy, true position)
    for _ in range(1500):
        obs, _, term, trunc, info = env.step(driver.act(obs, info))
        est = odo.update(obs, info["time"])
        track.append((info["time"], est[:2, 3].copy(), info["ground_truth"]["pose"][:3, 3].copy()))
        log = driver.attempt_log
        if log and "end_time" in log[0] or term or trunc:
            break
    env.close()
    attempt = driver.attempt_log[0]
    assert attempt.get("reached") is False, attempt
    times = np.array([t for t, _, _ in track])
    est_xy = np.array([e for _, e, _ in track])
    true_xyz = np.array([g for _, _, g in track]) - T0[:3, 3]
    heading = T0[:2, 0]  # the lane runs straight from the start up the ramp's axis
    # where the climb ends the encoders have counted metres the robot never made
    overshoot = est_xy[-1] @ [1.0, 0.0] - true_xyz[-1, :2] @ heading
    assert overshoot > 2.0, overshoot  # measured 3.4 m
    # while it is stuck (the driver's last stall_time s) the wheels spin; the body only jiggles
    stuck = times >= attempt["end_time"] - driver.stall_time
    est_dist = np.linalg.norm(np.diff(est_xy[stuck], axis=0), axis=1).sum()
    true_dist = np.linalg.norm(np.diff(true_xyz[stuck], axis=0), axis=1).sum()
    assert est_dist > 3.0 * true_dist, (est_dist, true_dist)  # measured 3.5 m vs 0.76 m
