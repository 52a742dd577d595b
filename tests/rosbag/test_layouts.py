"""Bags recorded elsewhere: the seed's published layout (ROS 2, x y z intensity only, ~31 Hz
IMU, no encoders) and a ROS 1 Velodyne layout (/velodyne_points with ring and time, /odom,
motion-capture truth, no /tf_static), both converted from one run of `slamgym record`
(conftest.py), replay and score as that run replayed from slamgym's own layout.

What differs between the layouts is known exactly: their x y z are float32 (slamgym's bag also
carries the float32 range, from which the float64 points are rebuilt), the seed's IMU keeps
every 6.4th sample. So the own-layout replay with its points rounded to float32 must give the
foreign replays' observations and scores *exactly*; the ~31 Hz IMU changes what the gyro
front-ends see, so theirs are compared with a tolerance.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from slamgym.envs.replay_env import BagReplayEnv
from slamgym.evaluation import SlamEvaluation
from slamgym.evaluation.frontends import make_frontend
from slamgym.rosbag.layout import BagLayout

METRICS = ("ate_m", "rte_pct", "rre_deg_per_m", "coverage", "distance_m", "n_poses")


class Float32Points(BagReplayEnv):
    """slamgym's layout with its points rounded to float32, as the other layouts store them."""

    def lidar_points(self, ranges):
        pts, times, rings = super().lidar_points(ranges)
        return pts.astype(np.float32).astype(np.float64), times, rings


def seed_layout(layouts) -> BagLayout:
    return BagLayout(gt_file=layouts["gt_tum"])


def velodyne_layout(layouts) -> BagLayout:
    return BagLayout(
        lidar_topic="/velodyne_points",
        imu_topic="/imu/data",
        odom_topic="/odom",
        gt_topic="/mocap/pose",
        extrinsics_file=layouts["extrinsics"],
    )


def _play(env):
    steps = [env.reset()]
    done = False
    while not done:
        obs, _, terminated, truncated, info = env.step(np.zeros(2))
        steps.append((obs, info))
        done = terminated or truncated
    return steps


def _score(env, frontends) -> dict:
    fes = {n: make_frontend(n, **kw) for n, kw in frontends.items()}
    ev = SlamEvaluation(env, fes, delta_m=1.0)
    _play(ev)
    out = {n: dict(r) for n, r in ev.results.items()}
    ev.close()
    return out


def test_foreign_observations_are_the_recorded_ones(layouts):
    own = Float32Points(layouts["own"])
    seed = BagReplayEnv(layouts["seed"], seed_layout(layouts))
    velo = BagReplayEnv(layouts["velodyne"], velodyne_layout(layouts))
    assert velo.bag.extrinsics_source == str(layouts["extrinsics"])
    assert seed.bag.extrinsics_source == "/tf_static"
    for env in (seed, velo):
        for key in ("lidar", "imu"):
            np.testing.assert_allclose(env.extrinsics[key], own.extrinsics[key], atol=1e-12)
    assert 31.0 < seed.imu.config.rate_hz < 31.5
    # stepped together: lidar_points gives a foreign bag's recorded points for its latest
    # observation (any other ranges get the model's grid directions)
    steps = [(own.reset(), seed.reset(), velo.reset())]
    ks, finished = set(), False
    while not finished:
        (oa, ia), (ob, ib), (oc, ic) = steps[-1]
        assert ia["time"] == pytest.approx(ib["time"], abs=1e-9)
        assert ia["time"] == pytest.approx(ic["time"], abs=1e-9)
        for info in (ib, ic):
            np.testing.assert_allclose(
                info["ground_truth"]["pose"], ia["ground_truth"]["pose"], atol=1e-12
            )
        if len(steps) > 1:  # not the reset observation
            want = own.lidar_points(oa["lidar"])
            for env, obs in ((seed, ob), (velo, oc)):
                got = env.lidar_points(obs["lidar"])
                for g, w in zip(got, want):  # xyz, time (rebuilt: seed), ring (rebuilt: seed)
                    np.testing.assert_array_equal(g, w)
            np.testing.assert_array_equal(oc["imu"], oa["imu"])  # 200 Hz: every sample
            # the ~31 Hz samples are the 200 Hz ones whose stamps fell in the revolution
            sel = np.isin(np.round(ia["imu_time"], 9), np.round(ib["imu_time"], 9))
            np.testing.assert_array_equal(ob["imu"], oa["imu"][sel])
            ks.add(len(ob["imu"]))
            assert seed.observation_space.contains(ob) and velo.observation_space.contains(oc)
        out = [env.step(np.zeros(2)) for env in (own, seed, velo)]
        steps.append(tuple((o[0], o[4]) for o in out))
        done = [o[2] for o in out]
        assert len(set(done)) == 1, done  # the same last scan
        finished = done[0]
    assert len(steps) > 30
    assert ks == {3, 4}  # the variable K of a 31 Hz IMU on a 10 Hz LiDAR
    for env in (own, seed, velo):
        env.close()


def test_foreign_scores_equal_the_own_layout(layouts):
    fes = {"wheel": {}, "kiss-icp": {}, "lidar-inertial": {}}
    own = _score(Float32Points(layouts["own"]), fes)
    velo = _score(BagReplayEnv(layouts["velodyne"], velodyne_layout(layouts)), fes)
    seed = _score(
        BagReplayEnv(layouts["seed"], seed_layout(layouts)), {"kiss-icp": {}, "lidar-inertial": {}}
    )
    seed_odom = _score(
        BagReplayEnv(layouts["seed_odom"], BagLayout(gt_topic="/ground_truth/odom")),
        {"kiss-icp": {}},
    )
    for name in fes:
        assert math.isfinite(own[name]["ate_m"]) and own[name]["ate_m"] > 1e-4, own[name]
    for got, names in ((velo, fes), (seed, ("kiss-icp",)), (seed_odom, ("kiss-icp",))):
        for name in names:  # the same inputs: the same numbers
            for key in METRICS:
                assert got[name][key] == pytest.approx(own[name][key], abs=1e-9), (name, key)
    # lidar-inertial on the ~31 Hz IMU: the gyro integrated from 3-4 samples a scan, not 20.
    # Measured on this run: ATE 0.01222 vs 0.01188 m (3 %); allowed: 25 %.
    li, li_own = seed["lidar-inertial"], own["lidar-inertial"]
    assert li["n_poses"] == li_own["n_poses"]
    assert abs(li["ate_m"] - li_own["ate_m"]) <= 0.25 * li_own["ate_m"], (li, li_own)


def test_variable_k_in_every_imu_frontend(layouts):
    """Every front-end reading obs["imu"] runs on the ~31 Hz IMU (K = 3 or 4), also when a
    revolution has no sample at all (K = 0, every 4th scan here), with /odom for the wheels."""

    class DropSomeImu(BagReplayEnv):
        def step(self, action):
            obs, r, term, trunc, info = super().step(action)
            if self._count % 4 == 0:
                obs["imu"] = obs["imu"][:0]
            return obs, r, term, trunc, info

    layout = BagLayout(gt_topic="/ground_truth/odom", odom_topic="/odom")
    fes = {
        "lidar-inertial": {},
        "vineslam-lidar-inertial": {},
        "lego-loam": {"imu": True},
        "slamgym-pgo": {},
        "kiss-icp": {"prediction": "wheel-imu"},
    }
    own = _score(BagReplayEnv(layouts["own"]), fes)
    got = _score(DropSomeImu(layouts["seed_odom"], layout), fes)
    for name in fes:
        assert got[name]["n_poses"] == own[name]["n_poses"]
        # measured on this ~4 s run: ATE within 1.4 mm of the 200 Hz replay's (lego-loam 0.0126
        # vs 0.0114 m, the largest); allowed: 1 cm
        assert abs(got[name]["ate_m"] - own[name]["ate_m"]) < 0.01, (name, got[name], own[name])
