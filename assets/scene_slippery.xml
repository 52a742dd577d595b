<!-- Slippery zone: a low-friction floor region. Seed Table 3.2; see envs/scenarios/slippery.py for the route. -->
<mujoco model="slamgym_slippery">
  <include file="common.xml"/>
  <include file="hall.xml"/>
  <include file="add_slippery.xml"/>
  <include file="robot.xml"/>
</mujoco>
