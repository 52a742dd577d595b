"""Score navigation agents: success rate, collisions, time-outs and path length over episodes.

An agent is anything with ``act(obs) -> action``; :func:`make_agent` builds the three the CLI
knows: ``random`` (uniform actions from a seeded generator), ``scripted``
(:class:`~slamgym.agents.goal_seeker.GoalSeeker`) and a trained SB3 model (a ``.zip`` path,
deterministic actions). Episode ``i`` is reset with seed ``seed + i``, so every agent meets the
same starts and goals.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np


class PolicyEvalError(ValueError):
    """An agent or an evaluation setting that cannot be used."""


@dataclass(frozen=True)
class EpisodeResult:
    seed: int
    success: bool
    collision: bool
    timeout: bool
    steps: int
    path_length_m: float
    start_goal_distance_m: float  # straight line from start to goal
    shortest_m: float  # lower bound of the path needed: straight line to the goal's tolerance
    final_goal_distance_m: float
    collision_with: str | None


@dataclass(frozen=True)
class PolicyScore:
    agent: str
    env_id: str
    episodes: int
    success_rate: float
    collision_rate: float
    timeout_rate: float
    mean_path_length_m: float  # over successful episodes (NaN if none)
    spl: float  # success weighted by shortest / driven length (Anderson et al. 2018)
    mean_steps: float
    wall_seconds: float

    def as_dict(self) -> dict:
        return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in
                asdict(self).items()}  # fmt: skip


class RandomAgent:
    """Uniform actions in [-1, 1]^2 from its own seeded generator."""

    def __init__(self, seed: int = 0) -> None:
        self.rng = np.random.default_rng(seed)

    def act(self, obs, info=None) -> np.ndarray:
        return self.rng.uniform(-1.0, 1.0, 2).astype(np.float32)


class ModelAgent:
    """A trained stable-baselines3 model (PPO or SAC ``.zip``), deterministic actions."""

    def __init__(self, path: str | Path) -> None:
        path = Path(path)
        if not path.is_file():
            raise PolicyEvalError(f"model file {str(path)!r} not found; expected an SB3 .zip")
        from slamgym.agents.training import load_model

        self.model = load_model(path)

    def act(self, obs, info=None) -> np.ndarray:
        action, _ = self.model.predict(obs, deterministic=True)
        return action


def make_agent(name: str, seed: int = 0):
    """``random``, ``scripted`` or the path of an SB3 model file."""
    if name == "random":
        return RandomAgent(seed)
    if name == "scripted":
        from slamgym.agents.goal_seeker import GoalSeeker

        return GoalSeeker()
    if name.endswith(".zip") or Path(name).is_file():
        return ModelAgent(name)
    raise PolicyEvalError(f"agent {name!r}; expected 'random', 'scripted' or a model .zip path")


def run_episodes(agent, env, episodes: int, seed: int = 0) -> list[EpisodeResult]:
    """Run ``episodes`` episodes of ``agent`` on ``env`` (reset seeds ``seed``, ``seed + 1``...)."""
    if not (isinstance(episodes, int) and episodes >= 1):
        raise PolicyEvalError(f"episodes = {episodes!r}; expected an integer >= 1")
    tolerance = float(getattr(env.unwrapped, "goal_tolerance", 0.0))
    out = []
    for i in range(episodes):
        obs, info = env.reset(seed=seed + i)
        if hasattr(agent, "reset"):
            agent.reset()
        start = float(info["goal_distance_m"])
        steps, done = 0, False
        while not done:
            obs, _, terminated, truncated, info = env.step(agent.act(obs, info))
            steps += 1
            done = terminated or truncated
        out.append(
            EpisodeResult(
                seed=seed + i,
                success=bool(info["is_success"]),
                collision=bool(info["collision"]),
                timeout=bool(truncated and not terminated),
                steps=steps,
                path_length_m=float(info["path_length_m"]),
                start_goal_distance_m=start,
                shortest_m=max(start - tolerance, 0.0),
                final_goal_distance_m=float(info["goal_distance_m"]),
                collision_with=info["collision_with"],
            )
        )
    return out


def score(agent_name: str, env_id: str, results: list[EpisodeResult], wall: float) -> PolicyScore:
    n = len(results)
    ok = [r for r in results if r.success]
    # SPL with the straight line to the goal's tolerance circle standing in for the shortest
    # path, which obstacles can only lengthen: a lower bound of the true SPL
    spl = sum(r.shortest_m / max(r.path_length_m, r.shortest_m, 1e-9) for r in ok)
    return PolicyScore(
        agent=agent_name,
        env_id=env_id,
        episodes=n,
        success_rate=len(ok) / n,
        collision_rate=sum(r.collision for r in results) / n,
        timeout_rate=sum(r.timeout for r in results) / n,
        mean_path_length_m=float(np.mean([r.path_length_m for r in ok])) if ok else math.nan,
        spl=spl / n,
        mean_steps=float(np.mean([r.steps for r in results])),
        wall_seconds=wall,
    )


def evaluate_agents(
    agents: list[str], env_id: str, episodes: int, seed: int = 0, env_kwargs: dict | None = None
) -> list[PolicyScore]:
    """Score each named agent on the same ``episodes`` episodes of ``env_id``."""
    import gymnasium as gym

    import slamgym  # noqa: F401  (registers the ids)

    scores = []
    for name in agents:
        agent = make_agent(name, seed)
        env = gym.make(env_id, **(env_kwargs or {}))
        wall = time.perf_counter()
        results = run_episodes(agent, env, episodes, seed)
        scores.append(score(name, env_id, results, time.perf_counter() - wall))
        env.close()
    return scores


def format_scores(scores: list[PolicyScore]) -> str:
    head = ("agent", "success", "collision", "timeout", "path m", "SPL", "steps")
    rows = [head] + [
        (
            Path(s.agent).name,
            f"{s.success_rate:.2f}",
            f"{s.collision_rate:.2f}",
            f"{s.timeout_rate:.2f}",
            "–" if math.isnan(s.mean_path_length_m) else f"{s.mean_path_length_m:.1f}",
            f"{s.spl:.2f}",
            f"{s.mean_steps:.0f}",
        )
        for s in scores
    ]
    widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(r, widths)) for r in rows)
