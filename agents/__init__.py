"""Agents that produce actions: the scripted route follower (teleop stand-in), the scripted
goal seeker of the navigation task, RL training (``slamgym.agents.training``) and policy
evaluation (``slamgym.agents.policy_eval``)."""

from slamgym.agents.goal_seeker import GoalSeeker
from slamgym.agents.route_follower import RouteFollower

__all__ = ["GoalSeeker", "RouteFollower"]
