<!-- Dynamic: the hall with three walking people. Seed Table 3.2; see envs/scenarios/dynamic.py for the route. -->
<mujoco model="slamgym_dynamic">
  <include file="common.xml"/>
  <include file="hall.xml"/>
  <include file="floor.xml"/>
  <include file="add_dynamic.xml"/>
  <include file="robot.xml"/>
</mujoco>
