<!-- Modular-E-like robot: two chassis modules, front-wheel differential drive, passive rear ball
     casters, front sensor mast (VLP-16 on top, camera below it, IMU in the front module).
     base_link sits on the driven-wheel axle, x forward, y left, z up (REP 103).
     Names and wheel radius / wheel base are mirrored in slamgym/constants.py. -->
<mujoco>
  <default>
    <default class="robot_visual">
      <geom group="1" contype="0" conaffinity="0" density="0"/>
    </default>
    <default class="robot_collision">
      <geom group="3" friction="0.9 0.005 0.0001" condim="3"/>
    </default>
  </default>
  <worldbody>
    <body name="base_link" pos="0 0 0.16">
      <freejoint name="base_free"/>
      <!-- mass / inertia: front module with motors 32 kg, rear module 28 kg, battery 14 kg low in
           the rear, mast + sensors ~4 kg; total with wheels and casters ~87 kg -->
      <geom name="front_module" class="robot_collision" type="box" size="0.215 0.25 0.14" pos="-0.035 0 0.10" mass="32" material="robot_body"/>
      <geom name="rear_module" class="robot_collision" type="box" size="0.28 0.25 0.14" pos="-0.60 0 0.10" mass="28" material="robot_body"/>
      <geom name="battery" class="robot_visual" type="box" size="0.2 0.18 0.06" pos="-0.55 0 0.0" mass="14" density="1000" material="robot_accent"/>
      <geom name="mast" class="robot_visual" type="box" size="0.025 0.025 0.25" pos="0.12 0 0.49" mass="2.5" density="1000" material="robot_accent"/>
      <geom name="lidar_housing" class="robot_visual" type="cylinder" size="0.0516 0.0359" pos="0.12 0 0.776" mass="0.83" density="1000" material="robot_body"/>
      <geom name="camera_housing" class="robot_visual" type="box" size="0.02 0.05 0.02" pos="0.15 0 0.68" mass="0.3" density="1000" material="robot_body"/>
      <site name="lidar" pos="0.12 0 0.8" size="0.01"/>
      <site name="imu" pos="0.0 0 0.12" size="0.01"/>
      <camera name="front_camera" pos="0.175 0 0.68" xyaxes="0 -1 0 0 0 1" fovy="80"/>

      <body name="left_wheel" pos="0 0.31 0">
        <joint name="left_wheel_joint" type="hinge" axis="0 1 0" damping="0.05"/>
        <geom name="left_wheel_tyre" class="robot_collision" type="sphere" size="0.16" mass="3.5"/>
        <geom class="robot_visual" type="cylinder" size="0.16 0.04" zaxis="0 1 0" material="tyre"/>
      </body>
      <body name="right_wheel" pos="0 -0.31 0">
        <joint name="right_wheel_joint" type="hinge" axis="0 1 0" damping="0.05"/>
        <geom name="right_wheel_tyre" class="robot_collision" type="sphere" size="0.16" mass="3.5"/>
        <geom class="robot_visual" type="cylinder" size="0.16 0.04" zaxis="0 1 0" material="tyre"/>
      </body>
      <body name="left_caster" pos="-0.85 0.2 -0.08">
        <joint name="left_caster_joint" type="ball" damping="0.01"/>
        <geom name="left_caster_ball" class="robot_collision" type="sphere" size="0.08" mass="1.0" material="tyre"/>
      </body>
      <body name="right_caster" pos="-0.85 -0.2 -0.08">
        <joint name="right_caster_joint" type="ball" damping="0.01"/>
        <geom name="right_caster_ball" class="robot_collision" type="sphere" size="0.08" mass="1.0" material="tyre"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <!-- velocity-controlled hub motors, torque-limited: ctrl = wheel speed (rad/s) -->
    <velocity name="left_motor" joint="left_wheel_joint" kv="100" forcerange="-50 50"/>
    <velocity name="right_motor" joint="right_wheel_joint" kv="100" forcerange="-50 50"/>
  </actuator>
  <sensor>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
  </sensor>
</mujoco>
