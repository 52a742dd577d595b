<!-- Ramp 30 deg: a 30 deg ramp the robot tries and fails to climb. Seed Table 3.2; see envs/scenarios/ramp30.py for the route. -->
<mujoco model="slamgym_ramp30">
  <include file="common.xml"/>
  <include file="hall.xml"/>
  <include file="floor.xml"/>
  <include file="add_ramp30.xml"/>
  <include file="robot.xml"/>
</mujoco>
