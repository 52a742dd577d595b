"""Wheel odometry: the seed's differential-drive model (eq. 3.1-3.2) on the encoder angles.

The model itself is :class:`slamgym.odometry.DiffDriveOdometry` (the recorder's ``/odom`` uses
it too). On a recording without encoders but with an odometry topic, ``obs["odom"]``
(odom<-base_link as the robot's base driver published it) is the estimate, relative to its
first pose. It trusts the wheels completely, so slip (oily floor) and wheels spinning on a
too-steep ramp show up as motion that never happened, and a slope shortens the true horizontal
travel: that is what this front-end is for.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from slamgym.frontend import Frontend, FrontendSpec
from slamgym.odometry import DiffDriveOdometry


class WheelOdometry(Frontend):
    name = "wheel"

    def __init__(self) -> None:
        self.spec: FrontendSpec | None = None
        self.model: DiffDriveOdometry | None = None
        self._odom_pose: np.ndarray | None = None

    def reset(self, spec: FrontendSpec) -> None:
        self.spec = spec
        self.model = DiffDriveOdometry(spec.wheel_radius, spec.wheel_base)
        self._odom0: np.ndarray | None = None  # inverse of the first recorded odometry pose
        self._odom_pose: np.ndarray | None = None

    def update(self, obs: dict[str, Any], time: float) -> np.ndarray:
        if self.model is None:
            raise RuntimeError("WheelOdometry.update() before reset(spec)")
        if "wheels" not in obs and "odom" in obs:  # a recording's odometry, no encoders
            odom = np.asarray(obs["odom"], dtype=float)
            if self._odom0 is None:
                self._odom0 = np.linalg.inv(odom)
            self._odom_pose = self._odom0 @ odom
            return self._odom_pose.copy()
        if "wheels" not in obs:
            raise KeyError("wheel odometry needs obs['wheels'] (encoders) or obs['odom']")
        return self.model.update(obs["wheels"], time)

    def pose(self) -> np.ndarray:
        """Current odom<-base_link (4,4)."""
        if self._odom_pose is not None:
            return self._odom_pose.copy()
        return np.eye(4) if self.model is None else self.model.pose()

    def requires(self) -> frozenset[str]:
        return frozenset({"wheels"})  # or "odom" in its place

    def config(self) -> dict[str, Any]:
        spec = self.spec
        return {
            "name": self.name,
            "model": "differential drive, seed eq. 3.1-3.2 (explicit Euler)",
            "wheel_radius": None if spec is None else spec.wheel_radius,
            "wheel_base": None if spec is None else spec.wheel_base,
            "encoder_resolution": None if spec is None else spec.encoder_resolution,
        }
