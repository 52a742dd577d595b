"""benchmarks/graph_replay.py: the graph over a recorded odometry gives the live graph's poses."""

import gymnasium as gym
import numpy as np
import pytest
from bench_scripts import load_script

from slamgym.agents import RouteFollower
from slamgym.evaluation.frontends import FrontendSpec
from slamgym.evaluation.frontends.slamgym_pgo import SlamgymPgo

graph_replay = load_script("graph_replay")


def test_the_graph_over_recorded_poses_is_the_live_graph():
    """4 s of Static with slamgym-pgo over the wheel odometry, then the same graph over the
    wheel poses it was fed: every output equal, bit for bit."""
    env = gym.make("slamgym/Static-v0", laps=0.1, max_episode_steps=40)
    obs, info = env.reset(seed=0)
    spec = FrontendSpec.from_env(env)
    live = SlamgymPgo("wheel")
    live.reset(spec)
    fed, out, seq = [], [], []
    update = live.odometry.update

    def spy(o, t):
        fed.append(np.array(update(o, t)))
        return fed[-1]

    live.odometry.update = spy
    driver = RouteFollower(env.unwrapped)
    done = False
    while not done:
        seq.append((obs, info["time"], info["ground_truth"]["pose"]))
        out.append(np.array(live.update(obs, info["time"])))
        obs, _, term, trunc, info = env.step(driver.act(obs, info))
        done = term or trunc
    env.close()
    assert live.stats["keyframes"] >= 2
    again, replayed = graph_replay.run_graph(spec, seq, np.array(fed), "wheel", {})
    np.testing.assert_array_equal(np.array(replayed), np.array(out))
    assert again.stats == live.stats
    with pytest.raises(IndexError, match="3 poses, asked for pose 3"):
        short = graph_replay.RecordedOdometry(np.array(fed[:3]), "short")
        for _ in range(4):
            short.update(None, 0.0)
