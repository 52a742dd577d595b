<!-- Static: the unmodified hall (baseline sequence). Seed Table 3.2; see envs/scenarios/static.py for the route. -->
<mujoco model="slamgym_static">
  <include file="common.xml"/>
  <include file="hall.xml"/>
  <include file="floor.xml"/>
  <include file="robot.xml"/>
</mujoco>
