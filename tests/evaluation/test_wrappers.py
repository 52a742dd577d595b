import gymnasium as gym
import numpy as np
import pytest

from slamgym.agents import RouteFollower
from slamgym.evaluation.frontends import make_frontend
from slamgym.evaluation.metrics import evaluate
from slamgym.evaluation.wrappers import RESULT_FIELDS, SlamEvaluation


class Spy:
    """Wheel odometry that also records what it is given."""

    def __init__(self):
        self.calls = []
        self.inner = make_frontend("wheel")

    def reset(self, spec):
        self.inner.reset(spec)

    def update(self, obs, time):
        self.calls.append((set(obs), time))
        return self.inner.update(obs, time)

    def config(self):
        return {}


class Parked:
    """Claims the robot never moved."""

    def reset(self, spec):
        pass

    def update(self, obs, time):
        return np.eye(4)

    def config(self):
        return {}


def run_episode(env):
    obs, info = env.reset(seed=0)
    driver = RouteFollower(env.unwrapped)
    while True:
        obs, _, terminated, truncated, info = env.step(driver.act(obs, info))
        if terminated or truncated:
            return info


def test_scores_every_frontend_at_episode_end_and_never_leaks_ground_truth():
    spy = Spy()
    env = SlamEvaluation(
        gym.make("slamgym/Static-v0", laps=0.12),
        frontends={"wheel": make_frontend("wheel"), "spy": spy, "parked": Parked()},
        delta_m=10.0,
    )
    info = run_episode(env)
    slam = info["slam"]
    for name in ("wheel", "spy"):
        assert set(RESULT_FIELDS) <= set(slam[name])
        assert slam[name]["coverage"] == pytest.approx(1.0)
        assert slam[name]["seconds_per_scan"] >= 0
    gt, est = env.trajectories()
    assert slam["wheel"]["distance_m"] == pytest.approx(gt.path_length, rel=0.05)
    # the wrapper reports exactly what the metrics library computes on the same trajectories
    direct = evaluate(gt, est["wheel"], delta_m=10.0)
    assert slam["wheel"]["ate_m"] == direct.ate_m and slam["wheel"]["rte_pct"] == direct.rte_pct
    assert slam["spy"]["ate_m"] == slam["wheel"]["ate_m"]
    # an estimate that never moves cannot be aligned: a named error, not a number
    assert np.isnan(slam["parked"]["ate_m"]) and "Error" in slam["parked"]["error"]
    keys = set().union(*(k for k, _ in spy.calls))
    # observations only (the realistic profile adds the calibrated reflectivity): no ground
    # truth, no info
    assert keys == {"lidar", "imu", "wheels", "lidar_intensity"}
    assert [t for _, t in spy.calls] == list(gt.stamps)
    env.close()


def test_too_short_for_delta_reports_the_reason_instead_of_numbers():
    env = SlamEvaluation(
        gym.make("slamgym/Static-v0", laps=0.02),
        frontends={"wheel": make_frontend("wheel")},
        delta_m=50.0,
    )
    info = run_episode(env)
    record = info["slam"]["wheel"]
    assert np.isnan(record["rte_pct"]) and "error" in record
    env.close()


def test_works_inside_a_vector_env():
    def factory():
        return SlamEvaluation(
            gym.make("slamgym/SymmetricCorridor-v0", max_episode_steps=150),
            frontends={"wheel": make_frontend("wheel")},
            delta_m=2.0,
        )

    envs = gym.vector.SyncVectorEnv([factory, factory])
    envs.reset(seed=[0, 1])
    done = np.zeros(2, bool)
    ate = {}
    for _ in range(600):
        action = np.array([[0.6, 0.3], [0.5, -0.2]], np.float32)  # two arcs
        _, _, term, trunc, info = envs.step(action)
        if "slam" in info:
            for i in np.flatnonzero(info["_slam"]):
                ate[i] = info["slam"]["wheel"]["ate_m"][i]
        done |= term | trunc
        if done.all():
            break
    assert done.all() and set(ate) == {0, 1}
    assert all(np.isfinite(v) for v in ate.values())
    envs.close()


def test_needs_frontends_and_a_positive_delta():
    with pytest.raises(ValueError, match="front-end"):
        SlamEvaluation(gym.make("slamgym/Static-v0"), frontends={})
    with pytest.raises(ValueError, match="delta_m"):
        SlamEvaluation(gym.make("slamgym/Static-v0"), frontends={"s": Spy()}, delta_m=-1)


class Crashes:
    """Wheel odometry that raises on its fourth update, as a diverging system might."""

    def __init__(self):
        self.inner = make_frontend("wheel")
        self.calls = 0

    def reset(self, spec):
        self.inner.reset(spec)
        self.calls = 0

    def update(self, obs, time):
        self.calls += 1
        if self.calls == 4:
            raise RuntimeError("Indeterminate linear system")
        return self.inner.update(obs, time)

    def config(self):
        return {}


class GoesNaN(Parked):
    def update(self, obs, time):
        return np.full((4, 4), np.nan) if time > 0.25 else np.eye(4)


def test_a_failing_frontend_is_scored_as_failed_and_the_others_go_on(caplog):
    crashes = Crashes()
    env = SlamEvaluation(
        gym.make("slamgym/Static-v0", laps=0.01),
        frontends={"crashes": crashes, "wheel": make_frontend("wheel"), "nan": GoesNaN()},
        delta_m=0.5,
    )
    info = run_episode(env)
    slam = info["slam"]
    assert crashes.calls == 4  # never called again after it raised
    assert slam["crashes"]["error"].startswith("front-end failed at t = 0.30 s: RuntimeError")
    assert np.isnan(slam["crashes"]["ate_m"]) and np.isnan(slam["crashes"]["rte_pct"])
    assert slam["nan"]["error"].startswith("front-end failed at t = 0.30 s: ValueError")
    assert np.isfinite(slam["wheel"]["ate_m"]) and slam["wheel"].get("error") is None
    gt, est = env.trajectories()
    assert len(est["crashes"]) == 3 and np.array_equal(est["crashes"].stamps, gt.stamps[:3])
    assert len(est["wheel"]) == len(gt)
    assert "Indeterminate linear system" in caplog.text and "Traceback" in caplog.text
