"""A front-end of your own: the wheels' distance along the IMU's attitude (3-D dead reckoning).

slamgym bench --frontends wheel,examples.my_frontend:make --scenarios Ramp15 --laps 1
"""

import numpy as np
from scipy.spatial.transform import Rotation

from slamgym.frontend import Frontend


class WheelImu(Frontend):
    name = "wheel-imu"

    def reset(self, spec):
        self.radius = spec.wheel_radius
        self.R_bi = spec.extrinsics["imu"][:3, :3]  # base_link <- imu
        self.start = self.wheels = None
        self.pose = np.eye(4)

    def update(self, obs, time):
        w, x, y, z = obs["imu"][-1, 6:10]  # the IMU filter's attitude, world <- imu
        R = Rotation.from_quat([x, y, z, w]).as_matrix() @ self.R_bi.T  # world <- base_link
        wheels = np.asarray(obs["wheels"], dtype=float)
        if self.start is None:
            self.start, self.wheels = R, wheels
        forward = self.radius * np.mean(wheels - self.wheels)  # m driven since the last scan
        self.pose[:3, :3] = self.start.T @ R  # odom <- base_link
        self.pose[:3, 3] += forward * self.pose[:3, 0]  # along the robot's x axis, slopes too
        self.wheels = wheels
        return self.pose.copy()

    def config(self):
        return {"name": self.name, "wheel_radius": self.radius}


def make():
    return WheelImu()
