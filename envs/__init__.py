"""Gymnasium envs: the SLAM env class, the scenario specs and their registration."""

from slamgym.envs.scenarios import SCENARIOS, get_scenario

__all__ = ["SCENARIOS", "get_scenario"]
