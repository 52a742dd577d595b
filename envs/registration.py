"""Registers one Gymnasium id per scenario: ``slamgym/<Name>-v0`` -> SlamEnv(scenario=Name).

The navigation task: ``slamgym/Navigate-v0`` -> NavigateEnv (``scenario=`` keyword, Static by
default) and one ``slamgym/Navigate<Name>-v0`` per scenario.
"""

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
    register_navigation_envs()


NAVIGATE_ID = "slamgym/Navigate-v0"


def navigation_env_ids() -> list[str]:
    """``slamgym/Navigate-v0`` then ``slamgym/Navigate<Name>-v0`` for every scenario."""
    return [NAVIGATE_ID] + [f"slamgym/Navigate{name}-v0" for name in SCENARIOS]


def register_navigation_envs() -> None:
    """NavigateEnv ids; its own ``max_steps`` truncates episodes (no TimeLimit wrapper)."""
    entry = "slamgym.envs.navigate:NavigateEnv"
    if NAVIGATE_ID not in gym.registry:
        gym.register(id=NAVIGATE_ID, entry_point=entry)
    for name in SCENARIOS:
        env_id = f"slamgym/Navigate{name}-v0"
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry, kwargs={"scenario": name})
