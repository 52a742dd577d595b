"""Agents that produce actions: the scripted route follower (teleop stand-in)."""

from slamgym.agents.route_follower import RouteFollower

__all__ = ["RouteFollower"]
