"""kiss-slam front-end: configuration, the reset observation, and a short real episode."""

import json

import gymnasium as gym
import numpy as np
import pytest

from slamgym.agents import RouteFollower
from slamgym.evaluation import SlamEvaluation
from slamgym.evaluation.frontends import make_frontend


def test_config_is_resolved_plain_data():
    fe = make_frontend("kiss-slam")
    cfg = json.loads(json.dumps(fe.config()))
    assert cfg["name"] == "kiss-slam"
    odo = cfg["kiss_slam"]["odometry"]
    assert odo["preprocessing"]["max_range"] == 40.0 and odo["preprocessing"]["min_range"] == 0.9
    assert odo["mapping"]["voxel_size"] == 1.0
    assert cfg["kiss_slam"]["local_mapper"]["splitting_distance"] == 15.0
    with pytest.raises(ValueError, match="splitting_distance"):
        make_frontend("kiss-slam", splitting_distance=0.0)


def test_reset_observation_and_order():
    fe = make_frontend("kiss-slam")
    empty = {"lidar": np.zeros((16, 1800), np.float32)}
    with pytest.raises(RuntimeError, match="before reset"):
        fe.update(empty, 0.0)
    assert fe.loop_closures() == []


def test_static_episode_with_local_maps():
    """Static-v0, the first 20 s (~13 m): a new local map every 3 m, closures scored."""
    env = gym.make("slamgym/Static-v0", laps=0.1, max_episode_steps=200)
    fes = {"kiss-slam": make_frontend("kiss-slam", splitting_distance=3.0)}
    env = SlamEvaluation(env, fes)
    obs, info = env.reset(seed=0)
    np.testing.assert_array_equal(fes["kiss-slam"].update(obs, 0.0), np.eye(4))
    driver = RouteFollower(env.unwrapped)
    done = False
    while not done:
        obs, _, term, trunc, info = env.step(driver.act(obs, info))
        done = term or trunc
    record = info["slam"]["kiss-slam"]
    slam = fes["kiss-slam"].slam
    assert slam.local_map_graph.last_id >= 3
    assert len(fes["kiss-slam"]._node_stamps) == slam.local_map_graph.last_id + 1
    assert record["loop_closures"] is not None and record["false_closures"] == 0
    assert record["ate_m"] < 0.5
