"""vineslam-pgo: slamgym-pgo's graph over the vineslam particle filter. The registry builds it
from the two front-ends' own parts; on a short episode without a loop the graph reproduces the
filter (the planted-loop and look-alike tests of the graph are in tests/evaluation/pgo/)."""

import json

import gymnasium as gym
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from slamgym.agents import RouteFollower
from slamgym.evaluation.frontends import (
    BENCHMARK_FRONTENDS,
    FRONTENDS,
    FrontendSpec,
    make_frontend,
)
from slamgym.evaluation.frontends.slamgym_pgo import SlamgymPgo
from slamgym.evaluation.frontends.vineslam import VineSlam
from slamgym.realism import Realism


def test_registry_builds_the_graph_over_the_filter():
    fe = make_frontend("vineslam-pgo")
    assert isinstance(fe, SlamgymPgo) and isinstance(fe.odometry, VineSlam)
    cfg = json.loads(json.dumps(fe.config()))
    assert cfg["name"] == "vineslam-pgo" and cfg["odometry"] == "vineslam"
    assert cfg["odometry_config"]["name"] == "vineslam"
    assert cfg["odometry_config"]["prior"] == "lidar"  # vineslam's, the best prior measured
    assert cfg["odometry_config"]["fallback"] == "wheel"
    assert cfg["attitude"] == "imu"  # slamgym-pgo's default; three of its defaults differ:
    assert cfg["ground"] is False and cfg["wheel"] == "off"
    assert cfg["relinearize_threshold"] == 1e-4
    assert fe.requires() == fe.odometry.requires() | {"lidar", "imu"}
    pgo = make_frontend("slamgym-pgo").config()
    assert pgo["name"] == "slamgym-pgo" and pgo["relinearize_threshold"] == 0.01  # its own
    # the prior, the filter's options and the graph's parameters reach their parts
    options = {"particles": 7}
    fe = make_frontend("vineslam-pgo", prior="wheel", odometry_options=options, wheel="always")
    cfg = fe.config()
    assert cfg["odometry_config"]["prior"] == "wheel" and cfg["odometry_config"]["gyro"] is True
    assert cfg["odometry_config"]["particles"] == 7 and cfg["wheel"] == "always"
    assert fe.requires() == {"lidar", "wheels", "imu"}  # the wheel prior's gyro needs the IMU
    no_imu = make_frontend(
        "vineslam-pgo", prior="wheel", odometry_options={"gyro": False}, attitude="off"
    )
    assert no_imu.requires() == {"lidar", "wheels"}  # the wheel prior
    # run when named or with "all" (every registered name), not in the default eight
    assert "vineslam-pgo" in FRONTENDS and "vineslam-pgo" not in BENCHMARK_FRONTENDS


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="prior must be one of wheel, lidar, lidar-inertial"):
        make_frontend("vineslam-pgo", prior="gps")
    with pytest.raises(ValueError, match="prior="):
        make_frontend("vineslam-pgo", odometry_options={"prior": "wheel"})
    with pytest.raises(ValueError, match="particles"):
        make_frontend("vineslam-pgo", odometry_options={"particles": 0})
    with pytest.raises(ValueError, match="wheel = 'sometimes'"):
        make_frontend("vineslam-pgo", wheel="sometimes")
    with pytest.raises(TypeError, match="name = 3"):
        SlamgymPgo("wheel", name=3)


def test_without_a_loop_the_graph_follows_the_filter():
    """6 s of a Static lap (~3 m from rest) on the uneven floor: with the graph's own factors
    off, every output and every keyframe is the filter's pose at that scan; with its defaults
    the graph keeps the filter's x, y and holds z better."""
    env = gym.make("slamgym/Static-v0", laps=0.1, max_episode_steps=60, profile=Realism.realistic())
    plain = make_frontend(
        "vineslam-pgo",
        prior="wheel",
        odometry_options={"particles": 20},
        wheel="off",
        attitude="off",
        ground=False,
        floor=False,
    )
    full = make_frontend("vineslam-pgo", prior="wheel", odometry_options={"particles": 20})
    filter_poses = []
    update = plain.odometry.update

    def spy(obs, time):  # the filter's pose, as the graph receives it
        pose = update(obs, time)
        filter_poses.append(pose.copy())
        return pose

    plain.odometry.update = spy
    obs, info = env.reset(seed=0)
    spec = FrontendSpec.from_env(env)
    plain.reset(spec)
    full.reset(spec)
    driver = RouteFollower(env.unwrapped)
    stamps, out, out_full, gt = [], [], [], []
    T0 = np.linalg.inv(info["ground_truth"]["pose"])
    done = False
    while not done:
        stamps.append(info["time"])
        gt.append(T0 @ info["ground_truth"]["pose"])
        out.append(plain.update(obs, info["time"]))
        out_full.append(full.update(obs, info["time"]))
        obs, _, term, trunc, info = env.step(driver.act(obs, info))
        done = term or trunc
    env.close()
    out, out_full, filter_poses = np.array(out), np.array(out_full), np.array(filter_poses)
    assert np.linalg.norm(filter_poses[-1, :2, 3]) > 2.0  # it drove
    np.testing.assert_allclose(out, filter_poses, atol=1e-6)
    kf_stamps, kf_poses = plain.keyframe_poses()
    assert len(kf_stamps) >= 2 and plain.loop_closures() == []
    index = np.searchsorted(stamps, kf_stamps)
    np.testing.assert_allclose(np.asarray(stamps)[index], kf_stamps)
    np.testing.assert_allclose(kf_poses, filter_poses[index], atol=1e-6)
    # with its defaults (IMU attitude, floor levels; no ground motion) x, y stay the filter's and
    # z is held: the filter's z was 0.024 m off after these 3 m, the graph's 0.005 m
    gt = np.array(gt)
    gap_xy = np.linalg.norm(out_full[:, :2, 3] - filter_poses[:, :2, 3], axis=1)
    assert gap_xy.max() < 0.002, gap_xy.max()  # measured 0.07 mm
    z_err = {
        "filter": np.abs(filter_poses[:, 2, 3] - gt[:, 2, 3]).max(),
        "graph": np.abs(out_full[:, 2, 3] - gt[:, 2, 3]).max(),
    }
    assert z_err["graph"] < 0.015 and z_err["graph"] < 0.5 * z_err["filter"], z_err
    assert full.stats["attitude"] == full.stats["keyframes"] - 1 and full.stats["floor"] > 0


def test_ground_motion_is_off_because_it_drops_a_localisers_correction():
    """A case like Ramp30's (docs/vineslam.md): the filter, pitched 30 deg on the ramp, thinks
    it is 0.67 m behind and 0.24 m below where it is; back on the map it jumps forward.
    Rebuilding that step's rise from its rotation, as for a wheeled robot's motion, keeps only
    its body-frame x and y: the world displacement loses centimetres for good. vineslam-pgo
    turns it off; slamgym-pgo (KISS-ICP without the floor) keeps it."""
    from slamgym.evaluation.frontends.pgo.config import PgoConfig
    from slamgym.evaluation.frontends.pgo.vertical import GroundMotion

    assert make_frontend("vineslam-pgo").config()["ground"] is False
    assert make_frontend("vineslam-pgo", ground=True).config()["ground"] is True
    assert make_frontend("slamgym-pgo").config()["ground"] is True
    pitched = np.eye(4)
    pitched[:3, :3] = Rotation.from_euler("y", -30.0, degrees=True).as_matrix()
    jumped = pitched.copy()
    jumped[:3, 3] += [0.67, 0.0, 0.24]  # world-frame correction, no rotation (< 5 deg/s)
    moved = {}
    for ground in (True, False):
        motion = GroundMotion(PgoConfig(ground=ground))
        motion.start(pitched, 0.0)
        motion.advance(pitched, jumped, 0.1)
        moved[ground] = motion.pose[:3, 3] - pitched[:3, 3]
    np.testing.assert_allclose(moved[False], [0.67, 0.0, 0.24], atol=1e-12)
    # kept: the body-frame x (0.67 cos 30 + 0.24 sin 30 = 0.700 m) at zero rise, its body z
    # (-0.127 m) dropped, so the world displacement is (0.606, 0, 0.350): 6 cm short along
    # the lane and 11 cm too high
    np.testing.assert_allclose(moved[True], [0.606, 0.0, 0.350], atol=1e-3)
