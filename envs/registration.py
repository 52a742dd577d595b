"""Registers one Gymnasium id per scenario: ``slamgym/<Name>-v0`` -> SlamEnv(scenario=Name)."""

from __future__ import annotations

import math

import gymnasium as gym

from slamgym.constants import LIDAR_PERIOD
from slamgym.envs.scenarios import SCENARIOS, get_scenario

TIME_LIMIT_FACTOR = 1.5  # an episode may take this much longer than the seed's drive


def episode_steps(scenario: str, laps: float = 2.0) -> int:
    """Step limit for ``laps`` laps: 1.5 x the seed's Table 3.2 duration, scaled by laps / 2."""
    spec = get_scenario(scenario)
    return math.ceil(TIME_LIMIT_FACTOR * spec.table_duration_s * laps / 2.0 / LIDAR_PERIOD)


def register_envs() -> None:
    for name, spec in SCENARIOS.items():
        if spec.env_id in gym.registry:
            continue
        gym.register(
            id=spec.env_id,
            entry_point="slamgym.envs.slam_env:SlamEnv",
            kwargs={"scenario": name},
            max_episode_steps=episode_steps(name, 2.0),
        )
