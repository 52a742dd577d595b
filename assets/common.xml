<!-- Simulation options shared by every scene. 5 ms step = the IMU period (200 Hz); 20 steps = one LiDAR turn. -->
<mujoco>
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.005" integrator="implicitfast" gravity="0 0 -9.81" cone="elliptic" impratio="10">
    <!-- MuJoCo would silently reset a diverged state; we raise PhysicsError instead -->
    <flag autoreset="disable"/>
  </option>
  <size memory="4M"/>
  <visual>
    <global offwidth="800" offheight="800"/>
    <quality shadowsize="0"/>
    <map znear="0.001" zfar="2000"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>
  <asset>
    <texture name="floor_tex" type="2d" builtin="checker" rgb1="0.55 0.55 0.52" rgb2="0.5 0.5 0.48" width="512" height="512"/>
    <material name="floor" texture="floor_tex" texrepeat="40 40"/>
    <material name="wall" rgba="0.82 0.82 0.78 1"/>
    <material name="pillar" rgba="0.6 0.6 0.62 1"/>
    <material name="rack" rgba="0.15 0.3 0.65 1"/>
    <material name="rack_beam" rgba="0.9 0.45 0.1 1"/>
    <material name="machine" rgba="0.3 0.5 0.35 1"/>
    <material name="bench" rgba="0.55 0.4 0.25 1"/>
    <material name="ramp" rgba="0.8 0.7 0.2 1"/>
    <material name="slippery" rgba="0.3 0.55 0.85 1"/>
    <material name="person" rgba="0.85 0.35 0.3 1"/>
    <!-- hall furniture (assets/hall.xml) -->
    <material name="ceiling" rgba="0.7 0.72 0.74 1"/>
    <material name="steel" rgba="0.45 0.47 0.5 1"/>
    <material name="load" rgba="0.72 0.58 0.38 1"/>
    <material name="cabinet" rgba="0.85 0.86 0.82 1"/>
    <material name="office" rgba="0.75 0.78 0.8 1"/>
    <material name="fence" rgba="0.95 0.8 0.1 1"/>
    <material name="robot_arm" rgba="0.95 0.45 0.05 1"/>
    <material name="pallet" rgba="0.6 0.45 0.25 1"/>
    <material name="crate" rgba="0.5 0.35 0.2 1"/>
    <!-- scenario additions (assets/add_*.xml) -->
    <material name="corridor_wall" rgba="0.78 0.8 0.82 1"/>
    <material name="ramp_curb" rgba="0.15 0.15 0.15 1"/>
    <material name="robot_body" rgba="0.2 0.2 0.22 1"/>
    <material name="robot_accent" rgba="0.9 0.6 0.1 1"/>
    <material name="tyre" rgba="0.08 0.08 0.08 1"/>
  </asset>
  <default>
    <!-- Environment surfaces decide the friction of a contact (priority 1 beats the robot's 0):
         the coefficient is that of rubber on this surface. -->
    <default class="static">
      <geom group="0" priority="1" friction="0.9 0.005 0.0001" condim="3"/>
    </default>
  </default>
</mujoco>
