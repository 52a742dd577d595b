"""RouteFollower: the scripted driver that stands for the seed's joystick operator.

It drives the scenario's route lap after lap with pure pursuit on the ground-truth pose (the
operator could see the robot), at a cruise speed, slowing in turns, with the acceleration limits
of a joystick driver. It takes these from the env's ``drive_params``, which the env draws for
each episode from its seed (nominal: the scenario's 0.8 m/s, 1 m/s², 2 rad/s²; see
:mod:`slamgym.envs.variation`), so every command that drives the route drives the seed's run;
make the follower (or ``reset()`` it) after ``env.reset()``. On the slippery zone's oily floor
those accelerations are more than the tyres can transmit, so the wheels slip when it speeds up
and turns.

At an attempt waypoint (the 30° ramp deck) it drives straight at it; when the robot has stopped
making progress for ``stall_time_s`` it gives up, reverses to the previous waypoint and carries
on to the next one (the detour, ``spec.detours``); when it gets up, it drives on from the deck
to the waypoint after the detour. Whether the robot makes it up is decided by the physics
(friction, weight, motor torque), never by this driver.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from slamgym.envs.variation import DriveParams
from slamgym.transforms import rpy_from_mat


class RouteFollower:
    """``env`` is the unwrapped SlamEnv; ``cruise_speed`` (m/s), ``max_accel`` (m/s²) and
    ``max_angular_accel`` (rad/s²), when given, replace the env's ``drive_params``."""

    def __init__(
        self,
        env,
        lookahead_m: float = 1.5,
        cruise_speed: float | None = None,
        max_accel: float | None = None,
        max_angular_accel: float | None = None,
        max_angular_speed: float = 0.8,
        attempt_speed: float = 0.6,
        stall_time_s: float = 6.0,
        stall_distance_m: float = 0.3,
        reverse_speed: float = 0.4,
    ) -> None:
        spec = env.spec_data
        self.env = env
        self.route = np.asarray(env.route, dtype=float)
        self.attempts = set(spec.attempts)
        self.detours = set(spec.detours)
        self.lookahead = lookahead_m
        self._given = (cruise_speed, max_accel, max_angular_accel)
        self.max_angular_speed = max_angular_speed
        self.attempt_speed = attempt_speed
        self.stall_time = stall_time_s
        self.stall_distance = stall_distance_m
        self.reverse_speed = reverse_speed
        self.reset()

    def reset(self) -> None:
        """Start a lap from the beginning, with the speeds of the env's episode."""
        drive = getattr(self.env, "drive_params", None)
        if drive is None:
            drive = DriveParams.nominal(self.env.spec_data.cruise_speed)
        given = zip(self._given, (drive.cruise_speed, drive.max_accel, drive.max_angular_accel))
        self.cruise, self.max_accel, self.max_angular_accel = (
            float(mine) if mine is not None else env for mine, env in given
        )
        self.target = 1  # index of the waypoint being driven to
        self._leg_start = None  # start of the current leg when it is not route[target - 1]
        self.mode = "follow"  # follow | climb | retreat
        self._cmd = np.zeros(2)
        self._time = None
        self._history: deque[tuple[float, np.ndarray]] = deque()
        self.attempt_log: list[dict] = []  # one record per attempt: start/stop times, outcome

    # --- geometry ---------------------------------------------------------------------------
    def _wp(self, i: int) -> np.ndarray:
        return self.route[i % len(self.route)]

    def _prev(self) -> np.ndarray:
        return self._wp(self.target - 1) if self._leg_start is None else self._leg_start

    def _advance(self) -> None:
        self.target += 1
        self._leg_start = None

    def _lookahead_point(self, xy: np.ndarray) -> np.ndarray:
        a, b = self._prev(), self._wp(self.target)
        ab = b - a
        seg_len = float(np.linalg.norm(ab))
        t = float(np.clip(np.dot(xy - a, ab) / max(seg_len**2, 1e-12), 0.0, 1.0))
        remaining = self.lookahead - (1.0 - t) * seg_len
        if remaining <= 0 or (self.target % len(self.route)) in self.attempts:
            return a + ab * min(1.0, t + self.lookahead / max(seg_len, 1e-9))
        nxt = self.target + 1
        if nxt % len(self.route) in self.attempts:
            return b
        c = self._wp(nxt)
        bc = c - b
        return b + bc * min(1.0, remaining / max(float(np.linalg.norm(bc)), 1e-9))

    # --- control ------------------------------------------------------------------------------
    def act(self, obs, info) -> np.ndarray:
        T = info["ground_truth"]["pose"]
        now = float(info["time"])
        dt = 0.1 if self._time is None else max(now - self._time, 1e-3)
        self._time = now
        xy = T[:2, 3]
        yaw = rpy_from_mat(T[:3, :3])[2]
        v, w = self._command(xy, yaw, now)
        # a careful driver: bounded acceleration on both axes
        dv = np.clip(v - self._cmd[0], -self.max_accel * dt, self.max_accel * dt)
        dw = np.clip(w - self._cmd[1], -self.max_angular_accel * dt, self.max_angular_accel * dt)
        self._cmd = self._cmd + [dv, dw]
        return self._cmd.astype(np.float32)

    def _command(self, xy: np.ndarray, yaw: float, now: float) -> tuple[float, float]:
        target_xy = self._wp(self.target)
        is_attempt = (self.target % len(self.route)) in self.attempts
        if self.mode == "follow" and is_attempt:
            self.mode = "climb"
            self._history.clear()
            self.attempt_log.append({"start_time": now, "start_xy": xy.copy()})
        if self.mode == "climb":
            return self._climb(xy, yaw, now, target_xy)
        if self.mode == "retreat":
            return self._retreat(xy, yaw)
        # follow: advance past reached waypoints
        prev = self._prev()
        seg = target_xy - prev
        past_end = np.dot(xy - prev, seg) >= np.dot(seg, seg)
        if np.linalg.norm(xy - target_xy) < 1.0 or past_end:
            self._advance()
            return self._command(xy, yaw, now)
        return self._pursue(xy, yaw, self._lookahead_point(xy), self.cruise)

    def _pursue(self, xy, yaw, goal, speed) -> tuple[float, float]:
        d = goal - xy
        alpha = _wrap(math.atan2(d[1], d[0]) - yaw)
        # slow down with the heading error; turn nearly on the spot when it is large
        v = speed * max(0.0, math.cos(alpha)) ** 2
        w = 2.0 * max(v, 0.4) * math.sin(alpha) / self.lookahead
        return v, float(np.clip(w, -self.max_angular_speed, self.max_angular_speed))

    def _climb(self, xy, yaw, now, target_xy) -> tuple[float, float]:
        if np.linalg.norm(xy - target_xy) < 1.0:  # made it: carry on along the route
            self.attempt_log[-1].update(end_time=now, reached=True)
            self.mode = "follow"
            self._leg_start = target_xy.copy()  # on from the deck, past the detour
            self.target += 1
            while self.target % len(self.route) in self.detours:
                self.target += 1
            return self._command(xy, yaw, now)
        self._history.append((now, xy.copy()))
        while self._history and now - self._history[0][0] > self.stall_time:
            self._history.popleft()
        started = now - self.attempt_log[-1]["start_time"]
        moved = float(np.linalg.norm(xy - self._history[0][1]))
        if started > self.stall_time and moved < self.stall_distance:
            self.attempt_log[-1].update(end_time=now, reached=False, stuck_xy=xy.copy())
            self.mode = "retreat"
            return self._retreat(xy, yaw)
        return self._pursue(xy, yaw, target_xy, self.attempt_speed)

    def _retreat(self, xy, yaw) -> tuple[float, float]:
        back_to = self._prev()
        d = back_to - xy
        spur = self._wp(self.target) - back_to
        # near the start of the spur: a robot the slope turned sideways may face the waypoint
        # while still on the ramp; it keeps backing off until it is clear of it
        back_along = np.dot(xy - back_to, spur) <= 0.25 * np.dot(spur, spur)
        behind = np.dot(d, [math.cos(yaw), math.sin(yaw)]) > 0
        if np.linalg.norm(d) < 0.5 or (behind and back_along):
            # back at (or behind) the waypoint before the ramp: skip the deck, go on
            self.mode = "follow"
            self.route_skip()
            return 0.0, 0.0
        # drive backwards: point the robot's rear at the waypoint
        alpha = _wrap(math.atan2(d[1], d[0]) - (yaw + math.pi))
        # turning the body by w turns its rear by w too, whichever way it drives
        return -self.reverse_speed, float(np.clip(1.5 * alpha, -0.5, 0.5))

    def route_skip(self) -> None:
        """After a failed attempt the next leg starts from the waypoint before the attempt."""
        self._leg_start = self._wp(self.target - 1)
        self.target += 1


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi
