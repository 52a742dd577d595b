"""BagReplayEnv gives back what the simulator gave, and the harness scores it the same."""

from __future__ import annotations

import math

import numpy as np

from slamgym.envs.replay_env import BagReplayEnv
from slamgym.evaluation import SlamEvaluation
from slamgym.evaluation.frontends import FrontendSpec, make_frontend

FRONTENDS = ("wheel", "kiss-icp")  # as the online run in conftest.py


def _same_spec(a: FrontendSpec, b: FrontendSpec) -> None:
    for key in a.extrinsics:
        np.testing.assert_allclose(a.extrinsics[key], b.extrinsics[key], atol=1e-12)
    for name in (
        "wheel_radius",
        "wheel_base",
        "encoder_resolution",
        "lidar_rings",
        "lidar_columns",
        "lidar_min_range",
        "lidar_max_range",
        "lidar_period",
        "imu_rate_hz",
    ):
        assert getattr(a, name) == getattr(b, name), name


def test_replay_streams_the_online_observations(recorded):
    path, log, _, env, _ = recorded
    replay = BagReplayEnv(path)
    _same_spec(FrontendSpec.from_env(env), FrontendSpec.from_env(replay))
    keys = {"lidar", "imu", "wheels", "lidar_intensity"}  # a realistic recording
    assert set(replay.observation_space.spaces) == keys
    steps = [replay.reset()]
    done = False
    while not done:
        obs, _, terminated, truncated, info = replay.step(np.zeros(2))
        steps.append((obs, info))
        done = terminated or truncated
    assert len(steps) == len(log)
    for (obs, info), (want, want_info) in zip(steps, log):
        assert replay.observation_space.contains(obs)
        for key in keys:
            assert obs[key].dtype == want[key].dtype
            np.testing.assert_array_equal(obs[key], want[key])  # bit for bit
        assert abs(info["time"] - want_info["time"]) < 1e-9
        np.testing.assert_allclose(info["imu_time"], want_info["imu_time"], atol=1e-9)
        gt, want_gt = info["ground_truth"], want_info["ground_truth"]
        for key in ("pose", "linear_velocity", "angular_velocity"):
            np.testing.assert_allclose(gt[key], want_gt[key], atol=1e-12)
        pts, times, rings = replay.lidar_points(obs["lidar"])
        want_pts, want_times, want_rings = env.lidar_points(want["lidar"])
        np.testing.assert_array_equal(pts, want_pts)
        np.testing.assert_array_equal(times, want_times)
        np.testing.assert_array_equal(rings, want_rings)
    replay.close()


def test_replay_scores_equal_the_online_run(recorded):
    path, _, online, _, _ = recorded
    env = SlamEvaluation(BagReplayEnv(path), {n: make_frontend(n) for n in FRONTENDS}, delta_m=10.0)
    env.reset()
    done = False
    while not done:
        _, _, terminated, truncated, info = env.step(np.zeros(2))
        done = terminated or truncated
    replayed = info["slam"]
    for name in FRONTENDS:
        for key in ("ate_m", "rte_pct", "rre_deg_per_m", "coverage", "distance_m", "n_poses"):
            a, b = online[name][key], replayed[name][key]
            assert math.isfinite(a), (name, key, online[name])
            assert abs(a - b) <= 1e-9, (name, key, a, b)
    assert online["kiss-icp"]["ate_m"] > 1e-3  # a real estimate, not a copy of the truth
    env.close()
