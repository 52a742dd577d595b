"""The vineslam front-end: registry, prior selection, errors, and a short Static episode."""

import gymnasium as gym
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from slamgym.agents import RouteFollower
from slamgym.evaluation.frontends import FRONTENDS, FrontendSpec, make_frontend
from slamgym.evaluation.frontends.vineslam import VineSlam
from slamgym.evaluation.metrics import evaluate
from slamgym.evaluation.trajectory import Trajectory


def test_registry_names_and_priors():
    for name, prior in (
        ("vineslam", "lidar"),
        ("vineslam-wheel", "wheel"),
        ("vineslam-lidar", "lidar"),
        ("vineslam-lidar-inertial", "lidar-inertial"),
    ):
        fe = make_frontend(name)
        assert isinstance(fe, VineSlam) and fe.prior_name == prior
        assert fe.config()["prior"] == prior
        # the LiDAR priors can fail outright: the wheels propose a share, the estimate deskews
        lidar = prior != "wheel"
        assert fe.config()["fallback"] == ("wheel" if lidar else None)
        assert fe.config()["deskew_with"] == ("estimate" if lidar else "prior")
        assert fe.config()["gyro"] == (not lidar)  # VineSLAM's wheel-and-gyro increment
        assert fe.config()["slip_gain"] == (0.0 if lidar else 1.0)


def test_bad_and_missing_prior(monkeypatch):
    with pytest.raises(ValueError, match="prior must be one of wheel, lidar, lidar-inertial"):
        VineSlam(prior="gps")
    monkeypatch.delitem(FRONTENDS, "lidar")
    with pytest.raises(ValueError, match="'lidar' is not available"):
        make_frontend("vineslam-lidar")
    with pytest.raises(ValueError, match="particles"):
        VineSlam(particles=0)
    with pytest.raises(ValueError, match="fallback must be"):
        VineSlam(fallback="gps")
    with pytest.raises(ValueError, match="fallback_share"):
        VineSlam(fallback_share=1.0)
    with pytest.raises(ValueError, match="deskew_with"):
        VineSlam(deskew_with="imu")
    with pytest.raises(ValueError, match="gyro applies to the wheel prior only"):
        VineSlam(prior="lidar", gyro=True)
    with pytest.raises(ValueError, match="slip_gain must be"):
        VineSlam(slip_gain=-1.0)
    with pytest.raises(ValueError, match="gyro must be"):
        VineSlam(gyro="yes")
    with pytest.raises(RuntimeError, match="reset"):
        VineSlam().update({}, 0.0)


def test_static_episode_tracks_ground_truth():
    """8 s of a Static lap (about 5 m, from rest) on the realistic default's uneven floor: ATE,
    final error and yaw small, z held. Starting from rest the drive wheels slip there and the
    wheels' yaw runs 5 deg from the body's; without the gyro in the increment (VineSLAM's) the
    filter kept ~1.5 deg of it and ended 0.15 m off sideways (docs/vineslam.md)."""
    env = gym.make("slamgym/Static-v0")
    obs, info = env.reset(seed=0)
    driver = RouteFollower(env.unwrapped)
    fe = make_frontend("vineslam-wheel", particles=60)
    assert fe.config()["gyro"] is True
    fe.reset(FrontendSpec.from_env(env))
    T0 = np.linalg.inv(info["ground_truth"]["pose"])
    stamps, est, gt = [], [], []
    for _ in range(80):
        est.append(fe.update(obs, info["time"]))
        gt.append(T0 @ info["ground_truth"]["pose"])
        stamps.append(info["time"])
        obs, _, term, trunc, info = env.step(driver.act(obs, info))
        assert not (term or trunc)
    env.close()
    est, gt = np.array(est), np.array(gt)
    assert np.linalg.norm(gt[-1, :3, 3] - gt[0, :3, 3]) > 3.0
    result = evaluate(Trajectory(stamps, gt), Trajectory(stamps, est), delta_m=1.0)
    assert result.ate_m < 0.05, result.ate_m
    final = est[-1, :3, 3] - gt[-1, :3, 3]
    assert np.linalg.norm(final[:2]) < 0.04, final  # was 0.154 m sideways without the gyro
    assert np.linalg.norm(final) < 0.08, final
    yaw_err = [
        Rotation.from_matrix(np.linalg.inv(g[:3, :3]) @ e[:3, :3]).as_euler("ZYX")[0]
        for e, g in zip(est, gt)
    ]
    assert np.degrees(np.abs(yaw_err)).max() < 1.0  # was 2.8 deg
    assert np.abs(est[:, 2, 3]).max() < 0.05
    assert len(fe.semiplanes) >= 3  # floor, walls, ceiling
