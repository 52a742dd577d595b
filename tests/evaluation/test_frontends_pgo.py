"""slamgym-pgo through the registry and on a short real episode (the planted loop and
look-alike tests are in tests/evaluation/pgo/); the wrapper's closure judging."""

import json
import math

import gymnasium as gym
import numpy as np
import pytest

from slamgym.agents import RouteFollower
from slamgym.evaluation import SlamEvaluation
from slamgym.evaluation.frontends import FrontendSpec, make_frontend
from slamgym.evaluation.wrappers import judge_closures
from slamgym.realism import Realism


def test_registry_config_and_bad_arguments():
    fe = make_frontend("slamgym-pgo")
    cfg = json.loads(json.dumps(fe.config()))
    assert cfg["name"] == "slamgym-pgo" and cfg["odometry"] == "kiss-icp"
    assert cfg["odometry_config"]["name"] == "kiss-icp"
    assert cfg["odometry_config"]["prediction"] == "wheel-imu"
    assert cfg["odometry_config"]["crop_below"] == 0.15
    assert cfg["wheel"] == "degenerate" and cfg["keyframe_distance"] == 1.5
    assert make_frontend("slamgym-pgo", odometry="wheel").config()["odometry"] == "wheel"
    with pytest.raises(ValueError, match="unknown front-end 'nope'"):
        make_frontend("slamgym-pgo", odometry="nope")
    with pytest.raises(ValueError, match="wheel = 'sometimes'"):
        make_frontend("slamgym-pgo", wheel="sometimes")
    with pytest.raises(ValueError, match="search_radius"):
        make_frontend("slamgym-pgo", search_radius=0.0)
    with pytest.raises(RuntimeError, match="before reset"):
        fe.update({"lidar": np.zeros((16, 1800), np.float32)}, 0.0)


def _pose(x, y, yaw):
    T = np.eye(4)
    T[:2, :2] = [[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]]
    T[:2, 3] = [x, y]
    return T


def test_judge_closures_against_ground_truth():
    stamps = np.array([0.1, 0.2, 0.3])
    gt = np.array([_pose(0, 0, 0), _pose(5, 0, 0.5), _pose(0.2, 0.1, 0.02)])
    true = np.linalg.inv(gt[0]) @ gt[2]
    off_m = true @ _pose(0.6, 0.0, 0.0)
    off_deg = true @ _pose(0.0, 0.0, math.radians(6.0))
    near = true @ _pose(0.3, 0.2, math.radians(3.0))
    closures = [(0.1, 0.3, T) for T in (true, off_m, off_deg, near)]
    assert judge_closures(stamps, gt, closures) == [False, True, True, False]
    with pytest.raises(ValueError, match="0.25"):
        judge_closures(stamps, gt, [(0.25, 0.3, true)])


def test_static_episode_scores_closures():
    """Static-v0, the first 15 s (~9 m): runs in the wrapper, output first equals its odometry's,
    the record carries the closure counts."""
    # a level floor (the realistic profile without its uneven floor): what the floor-level
    # constraint assumes; on the uneven floor it holds z to the floor's relief, ~3 cm here
    level = Realism.realistic().without("floor")
    env = gym.make("slamgym/Static-v0", laps=0.1, max_episode_steps=150, profile=level)
    fes = {
        "slamgym-pgo": make_frontend(
            "slamgym-pgo",
            wheel="off",
            attitude="off",
            ground=False,
            floor=False,
            odometry_options={},
        ),
        "kiss-icp": make_frontend("kiss-icp"),
        "pgo-imu": make_frontend("slamgym-pgo", wheel="off", floor=False, odometry_options={}),
        "pgo": make_frontend("slamgym-pgo"),  # the default: cropped odometry, IMU, floor planes
    }
    env = SlamEvaluation(env, fes)
    obs, info = env.reset(seed=0)
    driver = RouteFollower(env.unwrapped)
    done = False
    while not done:
        obs, _, term, trunc, info = env.step(driver.act(obs, info))
        done = term or trunc
    record = info["slam"]["slamgym-pgo"]
    assert record["loop_closures"] == 0 and record["false_closures"] == 0  # no loop yet
    assert info["slam"]["kiss-icp"]["loop_closures"] is None
    _, est = env.trajectories()
    # the same kiss-icp inside: with no closure the graph reproduces it
    np.testing.assert_allclose(est["slamgym-pgo"].poses, est["kiss-icp"].poses, atol=1e-6)
    assert fes["slamgym-pgo"].stats["keyframes"] >= 4  # every 1.5 m
    # the IMU's gravity holds the flat floor's pitch, which KISS-ICP lets drift
    imu = fes["pgo-imu"].stats
    assert imu["attitude"] == imu["keyframes"] - 1
    pitch = {k: np.degrees(np.arcsin(-est[k].poses[:, 2, 0])) for k in ("kiss-icp", "pgo-imu")}
    worst = {k: np.abs(v).max() for k, v in pitch.items()}
    assert worst["kiss-icp"] > 1.0  # measured 1.51 deg on this level floor
    assert worst["pgo-imu"] < 0.5 * worst["kiss-icp"]  # measured 0.47 deg
    # the floor level holds height and tilt: one level, seen from every keyframe (some see it
    # twice: the floor peeled off in two parts)
    full = fes["pgo"]
    assert full.stats["floor"] >= full.stats["keyframes"] and len(full.graph.levels()) == 1
    gt, _ = env.trajectories()
    rise = gt.poses[:, 2, 3] - gt.poses[0, 2, 3]
    z_err = {k: np.abs(est[k].poses[:, 2, 3] - rise).max() for k in ("kiss-icp", "pgo")}
    assert z_err["kiss-icp"] > 0.07  # measured 0.107 m in 9 m
    assert z_err["pgo"] < 0.15 * z_err["kiss-icp"]  # measured 0.006 m
    assert record["ate_m"] < 0.5
    assert isinstance(FrontendSpec.from_env(env), FrontendSpec)
