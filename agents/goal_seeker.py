"""GoalSeeker: the scripted baseline of the navigation task, a reactive gap follower.

It sees exactly what a policy sees (the NavigateEnv observation: 360-beam scan, goal distance
and bearing, velocities) and has no map and no memory. Every step it tests ``headings``
candidate directions: a heading is open when no scan return lies in the straight corridor the
robot would sweep along it (half-width ``half_width`` m, length ``lookahead`` m or the goal
distance if shorter). It steers towards the open heading nearest the goal's bearing, drives
at ``speed`` scaled by how well it is aligned, and turns in place when nothing is open.
Its blind spots are the sensor's: returns under 0.9 m and obstacles below the lowest ring.
"""

from __future__ import annotations

import math

import numpy as np


class GoalSeeker:
    """``act(obs) -> action`` in [-1, 1]^2 for :class:`~slamgym.envs.navigate.NavigateEnv`."""

    def __init__(
        self,
        scan_range: float = 10.0,
        half_width: float = 0.6,
        lookahead: float = 2.5,
        headings: int = 72,
        speed: float = 0.8,
        turn_gain: float = 1.5,
    ) -> None:
        if not (half_width > 0 and lookahead > 0 and headings >= 4 and 0 < speed <= 1):
            raise ValueError(
                f"GoalSeeker(half_width={half_width!r}, lookahead={lookahead!r}, "
                f"headings={headings!r}, speed={speed!r}): expected positive widths and "
                "lengths, headings >= 4 and 0 < speed <= 1"
            )
        self.scan_range = float(scan_range)
        self.half_width = float(half_width)
        self.lookahead = float(lookahead)
        self.speed = float(speed)
        self.turn_gain = float(turn_gain)
        self.candidates = np.linspace(-math.pi, math.pi, headings, endpoint=False)
        beams = np.radians(np.arange(360.0))
        # (H, 360) beam angle relative to each candidate heading
        rel = beams[None, :] - self.candidates[:, None]
        self._cos, self._sin = np.cos(rel), np.abs(np.sin(rel))

    def reset(self) -> None:
        """No state between steps; present for the agent interface."""

    def act(self, obs: np.ndarray, info: dict | None = None) -> np.ndarray:
        obs = np.asarray(obs, dtype=float)
        ranges = obs[:360] * self.scan_range
        goal_dist = obs[360] * self.scan_range
        bearing = math.atan2(obs[362], obs[361])
        length = min(self.lookahead, goal_dist)
        ahead = ranges[None, :] * self._cos
        side = ranges[None, :] * self._sin
        blocked = ((ahead > 0) & (ahead < length) & (side < self.half_width)).any(axis=1)
        if blocked.all():
            return np.array([0.0, 1.0], dtype=np.float32)  # turn in place until a gap opens
        err = np.abs(_wrap(self.candidates - bearing))
        err[blocked] = np.inf
        heading = float(self.candidates[int(np.argmin(err))])
        if not blocked[int(np.argmin(np.abs(_wrap(self.candidates - bearing))))]:
            heading = bearing  # the goal itself is open: aim straight at it
        turn = float(np.clip(self.turn_gain * heading, -1.0, 1.0))
        forward = self.speed * max(0.0, math.cos(heading)) ** 2
        return np.array([forward, turn], dtype=np.float32)


def _wrap(a):
    return (np.asarray(a) + math.pi) % (2 * math.pi) - math.pi
