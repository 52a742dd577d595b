"""Simulated sensors: the VLP-16 LiDAR and its ray casting (``lidar``, ``raycast``), IMU,
wheel encoders and camera (their own modules).

Modules are imported by name (``from slamgym.sensors.lidar import Vlp16``) so that importing
one sensor does not pull in the others' dependencies.
"""
