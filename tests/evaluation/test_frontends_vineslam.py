"""The vineslam front-end: registry, prior selection, errors, and a short Static episode."""

import gymnasium as gym
import numpy as np
import pytest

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
    with pytest.raises(RuntimeError, match="reset"):
        VineSlam().update({}, 0.0)


def test_static_episode_tracks_ground_truth():
    """8 s of a Static lap (about 5 m, from rest): ATE and final error small, z held. On the
    flat floor of the ideal profile: on the realistic default's uneven floor this filter ends
    0.15 m off sideways (docs/vineslam.md), a weakness of the filter kept in view there."""
    env = gym.make("slamgym/Static-v0", profile="ideal")
    obs, info = env.reset(seed=0)
    driver = RouteFollower(env.unwrapped)
    fe = make_frontend("vineslam-wheel", particles=60)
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
    assert np.linalg.norm(est[-1, :3, 3] - gt[-1, :3, 3]) < 0.10
    assert np.abs(est[:, 2, 3]).max() < 0.05
    assert len(fe.semiplanes) >= 3  # floor, walls, ceiling
