"""Training and policy evaluation: learn() on every navigation env, outputs, baselines."""

import json
import math

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3 import PPO

from slamgym.agents.goal_seeker import GoalSeeker
from slamgym.agents.policy_eval import (
    PolicyEvalError,
    RandomAgent,
    evaluate_agents,
    run_episodes,
    score,
)
from slamgym.agents.training import TrainConfig, TrainingError, load_model, train
from slamgym.envs.registration import navigation_env_ids


@pytest.mark.parametrize("env_id", navigation_env_ids())
def test_ppo_learns_a_few_steps(env_id):
    env = gym.make(env_id)
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu")
    before = [p.detach().clone() for p in model.policy.parameters()]
    model.learn(total_timesteps=128)
    assert model.num_timesteps == 128
    changed = any(not np.allclose(a, b.detach()) for a, b in zip(before, model.policy.parameters()))
    assert changed  # the update really ran
    action, _ = model.predict(env.reset(seed=0)[0], deterministic=True)
    assert env.action_space.contains(action)
    env.close()


@pytest.mark.parametrize("algo, n_envs", [("ppo", 2), ("sac", 1)])
def test_train_writes_model_logs_and_checkpoints(tmp_path, algo, n_envs):
    steps = 256 if algo == "ppo" else 200
    config = TrainConfig(
        algo=algo,
        timesteps=steps,
        n_envs=n_envs,
        out=str(tmp_path),
        checkpoint_every=steps // 2,
        n_steps=64,
    )
    path = train(config)
    assert path.is_file() and type(load_model(path)).__name__ == algo.upper()
    record = json.loads((tmp_path / "training.json").read_text())
    assert record["timesteps_done"] >= steps and record["config"]["algo"] == algo
    assert list((tmp_path / "tb").rglob("events.out.tfevents*"))
    assert len(list((tmp_path / "checkpoints").glob(f"{algo}_*_steps.zip"))) >= 2


def test_bad_training_settings_are_named():
    with pytest.raises(TrainingError, match="algo"):
        TrainConfig(algo="dqn")
    with pytest.raises(TrainingError, match="n_envs"):
        TrainConfig(n_envs=0)


def test_scripted_baseline_beats_random_on_the_same_episodes():
    env = gym.make("slamgym/Navigate-v0", max_steps=100, goal_distance=(2.0, 5.0))
    scripted = run_episodes(GoalSeeker(), env, 8, seed=100)
    random = run_episodes(RandomAgent(0), env, 8, seed=100)
    # the same starts and goals for both
    assert [r.start_goal_distance_m for r in scripted] == [r.start_goal_distance_m for r in random]
    s, r = score("scripted", "x", scripted, 0.0), score("random", "x", random, 0.0)
    assert s.success_rate >= 0.5 and r.success_rate <= 0.25
    ok = [e for e in scripted if e.success]
    assert all(e.path_length_m >= e.start_goal_distance_m - 0.6 for e in ok)  # tolerance 0.5 m
    assert 0 < s.spl < s.success_rate  # nobody drives the straight line exactly
    assert math.isnan(r.mean_path_length_m) or r.success_rate > 0


def test_evaluate_agents_scores_a_saved_model(tmp_path):
    env = gym.make("slamgym/Navigate-v0")
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.save(tmp_path / "m.zip")
    scores = evaluate_agents(
        [str(tmp_path / "m.zip"), "random"], "slamgym/Navigate-v0", 2, env_kwargs={"max_steps": 50}
    )
    assert [s.episodes for s in scores] == [2, 2]
    assert all(0 <= s.success_rate + s.collision_rate + s.timeout_rate <= 1 + 1e-9 for s in scores)
    with pytest.raises(PolicyEvalError, match="agent"):
        evaluate_agents(["teleport"], "slamgym/Navigate-v0", 1)


def test_cli_evaluate_policy_writes_scores(tmp_path, capsys):
    from slamgym.cli import main

    out = tmp_path / "scores.json"
    code = main(
        ["evaluate-policy", "--episodes", "2", "--baselines", "scripted", "--json", str(out)]
    )
    assert code == 0
    scores = json.loads(out.read_text())
    assert [s["agent"] for s in scores] == ["scripted"] and scores[0]["episodes"] == 2
    assert "success" in capsys.readouterr().out


def test_cli_train_refuses_to_overwrite_and_bad_seeds(tmp_path, capsys):
    from slamgym.cli import main

    (tmp_path / "model.zip").write_bytes(b"")
    assert main(["train", "--out", str(tmp_path)]) == 1
    assert "exists" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["bench", "--seeds", "0,x"])
    assert "comma-separated integer seeds" in capsys.readouterr().err
