<!-- Symmetric corridor: two mirrored walls along the central aisle. Seed Table 3.2; see envs/scenarios/corridor.py for the route. -->
<mujoco model="slamgym_corridor">
  <include file="common.xml"/>
  <include file="hall.xml"/>
  <include file="floor.xml"/>
  <include file="add_corridor.xml"/>
  <include file="robot.xml"/>
</mujoco>
