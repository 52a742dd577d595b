"""Every MJCF name and robot constant in one place (dm_control / MuJoCo Playground convention).

Geom groups decide who sees what:

* ``GROUP_STATIC`` (0): the hall and scenario geometry that never moves. The LiDAR casts these
  with Open3D's Embree scene, built once per model.
* ``GROUP_ROBOT`` (1, visual) and ``GROUP_ROBOT_COLLISION`` (3): the robot. Never ray-cast, so
  the LiDAR cannot hit its own robot.
* ``GROUP_DYNAMIC`` (2): moving bodies (pedestrians). Cast with MuJoCo's own ray functions at the
  moment each LiDAR column fires.
"""

from __future__ import annotations

import math

# --- geom groups ---------------------------------------------------------------------------
GROUP_STATIC = 0
GROUP_ROBOT = 1
GROUP_DYNAMIC = 2
GROUP_ROBOT_COLLISION = 3

# --- MJCF names ------------------------------------------------------------------------------
BASE_BODY = "base_link"
FREE_JOINT = "base_free"
LEFT_WHEEL_JOINT = "left_wheel_joint"
RIGHT_WHEEL_JOINT = "right_wheel_joint"
LEFT_MOTOR = "left_motor"
RIGHT_MOTOR = "right_motor"
LEFT_WHEEL_GEOM = "left_wheel_tyre"
RIGHT_WHEEL_GEOM = "right_wheel_tyre"
CASTER_BODIES = ("left_caster", "right_caster")
LIDAR_SITE = "lidar"
IMU_SITE = "imu"
CAMERA = "front_camera"
SENSOR_GYRO = "imu_gyro"
SENSOR_ACCEL = "imu_accel"
SENSOR_QUAT = "imu_quat"
PEDESTRIAN_PREFIX = "pedestrian_"  # mocap bodies pedestrian_0, pedestrian_1, ...

# --- robot (Modular-E-like; values in robot.xml must match) ----------------------------------
WHEEL_RADIUS = 0.16  # m, driven front wheels
WHEEL_BASE = 0.62  # m, distance between the driven wheels (the seed's b in eq. 3.1)
MOTOR_TORQUE_LIMIT = 50.0  # N m per driven wheel
MAX_LINEAR_SPEED = 1.5  # m/s, action bound
MAX_ANGULAR_SPEED = 1.5  # rad/s, action bound

# --- timing ------------------------------------------------------------------------------------
PHYSICS_TIMESTEP = 0.005  # s; also the IMU period (200 Hz)
LIDAR_PERIOD = 0.1  # s; one env step = one LiDAR revolution
SUBSTEPS = round(LIDAR_PERIOD / PHYSICS_TIMESTEP)

# --- VLP-16 -------------------------------------------------------------------------------------
LIDAR_RINGS = 16
LIDAR_COLUMNS = 1800
LIDAR_ELEVATIONS_DEG = tuple(-15.0 + 2.0 * i for i in range(LIDAR_RINGS))
LIDAR_MIN_RANGE = 0.9
LIDAR_MAX_RANGE = 100.0

TWO_PI = 2.0 * math.pi
