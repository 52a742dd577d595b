"""``slamgym train``: PPO (default) or SAC on a navigation env with stable-baselines3.

Environments run in ``n_envs`` worker processes (``SubprocVecEnv``; ``DummyVecEnv`` for one),
each wrapped in SB3's ``Monitor`` so episode return, length and ``is_success`` reach the logs
(``rollout/success_rate``). The output folder gets TensorBoard event files (``tb/``),
checkpoints every ``checkpoint_every`` env steps (``checkpoints/``), the final ``model.zip``
and ``training.json`` (the resolved configuration, library versions, timesteps done, wall
time). Torch uses one thread per process: the env workers, not the 365-input MLP, are the work.
"""

from __future__ import annotations

import json
import platform
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

ALGOS = ("ppo", "sac")


class TrainingError(ValueError):
    """A training setting that cannot be used."""


@dataclass(frozen=True)
class TrainConfig:
    env_id: str = "slamgym/Navigate-v0"
    algo: str = "ppo"
    timesteps: int = 1_000_000
    n_envs: int = 2
    seed: int = 0
    out: str = "runs/navigate"
    checkpoint_every: int = 100_000  # env steps, summed over the envs
    env_kwargs: dict = field(default_factory=dict)
    net: tuple[int, ...] = (256, 256)
    n_steps: int = 1024  # PPO: steps per env between updates
    max_minutes: float | None = None  # stop early after this much wall time

    def __post_init__(self) -> None:
        if self.algo not in ALGOS:
            raise TrainingError(f"algo = {self.algo!r}; expected one of {', '.join(ALGOS)}")
        for name in ("timesteps", "n_envs", "checkpoint_every", "n_steps"):
            value = getattr(self, name)
            if not (isinstance(value, int) and value >= 1):
                raise TrainingError(f"{name} = {value!r}; expected an integer >= 1")
        if self.max_minutes is not None and not self.max_minutes > 0:
            raise TrainingError(f"max_minutes = {self.max_minutes!r}; expected a positive number")


def _make_env(env_id: str, env_kwargs: dict, rank: int, seed: int):
    def init():
        import gymnasium as gym
        import torch
        from stable_baselines3.common.monitor import Monitor

        import slamgym  # noqa: F401  (registers the ids in the worker)

        torch.set_num_threads(1)
        env = Monitor(gym.make(env_id, **env_kwargs), info_keywords=("is_success",))
        env.reset(seed=seed + 1000 * rank)
        env.action_space.seed(seed + 1000 * rank)
        return env

    return init


def make_vec_env(config: TrainConfig):
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    fns = [
        _make_env(config.env_id, config.env_kwargs, i, config.seed) for i in range(config.n_envs)
    ]
    if config.n_envs == 1:
        return DummyVecEnv(fns)
    return SubprocVecEnv(fns, start_method="forkserver")


def make_model(config: TrainConfig, env, tensorboard_log: str | None):
    from stable_baselines3 import PPO, SAC

    policy_kwargs = {"net_arch": list(config.net)}
    if config.algo == "ppo":
        return PPO(
            "MlpPolicy",
            env,
            n_steps=config.n_steps,
            batch_size=min(256, config.n_steps * config.n_envs),
            n_epochs=10,
            learning_rate=3e-4,
            gamma=0.99,
            gae_lambda=0.95,
            clip_range=0.2,
            ent_coef=0.0,
            policy_kwargs=policy_kwargs,
            tensorboard_log=tensorboard_log,
            seed=config.seed,
            device="cpu",
            verbose=0,
        )
    return SAC(
        "MlpPolicy",
        env,
        learning_rate=3e-4,
        buffer_size=300_000,
        batch_size=256,
        learning_starts=5_000,
        train_freq=1,
        gradient_steps=1,
        gamma=0.99,
        policy_kwargs=policy_kwargs,
        tensorboard_log=tensorboard_log,
        seed=config.seed,
        device="cpu",
        verbose=0,
    )


def train(config: TrainConfig, progress: bool = False) -> Path:
    """Train, write the output folder (see the module docstring), return the model path."""
    import torch
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback

    out = Path(config.out)
    out.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(1)
    env = make_vec_env(config)
    try:
        model = make_model(config, env, str(out / "tb"))
        ckpt = CheckpointCallback(
            save_freq=max(1, config.checkpoint_every // config.n_envs),
            save_path=str(out / "checkpoints"),
            name_prefix=config.algo,
        )
        wall = time.perf_counter()
        callbacks = [ckpt]
        if config.max_minutes is not None:
            callbacks.append(_WallClock(60.0 * config.max_minutes))
        model.learn(
            total_timesteps=config.timesteps,
            callback=CallbackList(callbacks),
            tb_log_name=config.algo,
            progress_bar=progress,
        )
        wall = time.perf_counter() - wall
        path = out / "model.zip"
        model.save(path)
        record = {
            "config": asdict(config),
            "timesteps_done": int(model.num_timesteps),
            "stopped_by_wall_clock": model.num_timesteps < config.timesteps,
            "wall_seconds": wall,
            "steps_per_second": model.num_timesteps / wall,
            "versions": _versions(),
            "machine": platform.platform(),
        }
        (out / "training.json").write_text(json.dumps(record, indent=2))
    finally:
        env.close()
    return path


def _WallClock(seconds: float):
    """An SB3 callback that stops learning once ``seconds`` of wall time have passed."""
    from stable_baselines3.common.callbacks import BaseCallback

    class WallClock(BaseCallback):
        def _on_training_start(self) -> None:
            self.deadline = time.perf_counter() + seconds

        def _on_step(self) -> bool:
            return time.perf_counter() < self.deadline

    return WallClock()


def load_model(path: str | Path):
    """An SB3 PPO or SAC model saved by :func:`train` (the algorithm read from the file)."""
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.save_util import load_from_zip_file

    data, _, _ = load_from_zip_file(path, device="cpu", load_data=True)
    policy = getattr(data.get("policy_class"), "__name__", "") if data else ""
    cls = SAC if policy.startswith("SAC") else PPO
    return cls.load(path, device="cpu")


def _versions() -> dict:
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for pkg in ("slamgym", "stable-baselines3", "torch", "gymnasium", "mujoco"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = None
    return out
