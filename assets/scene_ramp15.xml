<!-- Ramp 15 deg: a 15 deg ramp on the central aisle, driven up and down. Seed Table 3.2; see envs/scenarios/ramp15.py for the route. -->
<mujoco model="slamgym_ramp15">
  <include file="common.xml"/>
  <include file="hall.xml"/>
  <include file="floor.xml"/>
  <include file="add_ramp15.xml"/>
  <include file="robot.xml"/>
</mujoco>
