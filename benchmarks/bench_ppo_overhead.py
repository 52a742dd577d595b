"""PPO's own cost: env steps per second that SB3 PPO takes when the env costs nothing.

The same settings as ``slamgym train`` (``agents/training.py``: 2 envs, 1,024 steps each per
update, batch 256, 10 epochs, MLP 256-256, one torch thread) on an env with NavigateEnv's
spaces that returns zeros, so the figure is rollout collection plus updates alone: set it
beside ``bench_navigate.py``'s env figure to see how a training run's time splits. Pin to one
core for a one-core figure::

    taskset -c 1 .venv/bin/python benchmarks/bench_ppo_overhead.py --steps 20480
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np
from gymnasium import spaces


class ZeroCostEnv(gym.Env):
    """NavigateEnv's observation and action spaces, zeros for everything, 300-step episodes."""

    observation_space = spaces.Box(-np.inf, np.inf, (365,), np.float32)
    action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self._steps = 0
        return np.zeros(365, np.float32), {}

    def step(self, action):
        self._steps += 1
        return np.zeros(365, np.float32), 0.0, False, self._steps >= 300, {}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=20480, help="env steps to learn (20480)")
    args = p.parse_args(argv)
    if args.steps < 2048:
        p.error(f"--steps {args.steps}: expected at least 2048 (one PPO update)")
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    torch.set_num_threads(1)
    env = DummyVecEnv([ZeroCostEnv, ZeroCostEnv])
    model = PPO(
        "MlpPolicy",
        env,
        n_steps=1024,
        batch_size=256,
        n_epochs=10,
        policy_kwargs={"net_arch": [256, 256]},
        device="cpu",
        verbose=0,
    )
    cpu, wall = time.process_time(), time.perf_counter()
    model.learn(args.steps)
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    print(
        f"PPO alone: {args.steps / cpu:.0f} env steps per CPU second "
        f"({args.steps / wall:.0f} per wall second), {args.steps} steps"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
