"""Wheel odometry: the seed's differential-drive model (eq. 3.1-3.2) on the encoder angles.

Planar by construction: base_link moves in the odom x-y plane, z, roll and pitch stay 0. It
trusts the wheels completely, so slip (oily floor) and wheels spinning on a too-steep ramp
show up as motion that never happened, and a slope shortens the true horizontal travel: that
is what this front-end is for.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from slamgym.evaluation.frontends.base import Frontend, FrontendSpec


class WheelOdometry(Frontend):
    name = "wheel"

    def __init__(self) -> None:
        self.spec: FrontendSpec | None = None
        self.x = self.y = self.theta = 0.0

    def reset(self, spec: FrontendSpec) -> None:
        self.spec = spec
        self.x = self.y = self.theta = 0.0
        # the encoders count from zero at the start of the sequence (t = 0)
        self._wheels = np.zeros(2)
        self._time = 0.0

    def update(self, obs: dict[str, Any], time: float) -> np.ndarray:
        if self.spec is None:
            raise RuntimeError("WheelOdometry.update() before reset(spec)")
        wheels = np.asarray(obs["wheels"], dtype=float)
        dt = float(time) - self._time
        d_left, d_right = wheels - self._wheels
        if dt <= 0.0:
            if d_left or d_right:
                raise ValueError(
                    f"encoders moved but time did not advance ({self._time} -> {time} s); "
                    "pass the sim time of each observation"
                )
            return self.pose()
        r, b = self.spec.wheel_radius, self.spec.wheel_base
        w_left, w_right = d_left / dt, d_right / dt  # wheel angular velocities, rad/s
        v = 0.5 * r * (w_right + w_left)  # eq. 3.1
        omega = r / b * (w_right - w_left)
        self.x += v * math.cos(self.theta) * dt  # eq. 3.2, with the heading before the step
        self.y += v * math.sin(self.theta) * dt
        self.theta += omega * dt
        self._wheels, self._time = wheels, float(time)
        return self.pose()

    def pose(self) -> np.ndarray:
        """Current odom<-base_link (4,4)."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        T = np.eye(4)
        T[:2, :2] = [[c, -s], [s, c]]
        T[:2, 3] = self.x, self.y
        return T

    def config(self) -> dict[str, Any]:
        spec = self.spec
        return {
            "name": self.name,
            "model": "differential drive, seed eq. 3.1-3.2 (explicit Euler)",
            "wheel_radius": None if spec is None else spec.wheel_radius,
            "wheel_base": None if spec is None else spec.wheel_base,
            "encoder_resolution": None if spec is None else spec.encoder_resolution,
        }
