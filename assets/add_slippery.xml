<!-- Slippery zone: a low-traction floor region of 20 m x 15 m (x 3..23, y -7.5..7.5), e.g. an
     oily or polished patch. The floor here is tiled instead of one plane (floor.xml), so the zone
     lies flush with the rest of the floor (all tops at z = 0: no step to climb at its edge) and a
     wheel on it touches only the zone. Priority 2 makes its friction decide every contact on it.
     THE zone's friction lives only here (the scenario spec reads it from this file). -->
<mujoco>
  <worldbody>
    <geom name="slippery_zone" class="static" type="box" material="slippery" priority="2"
          friction="0.08 0.005 0.0001" pos="13 0 -0.05" size="10 7.5 0.05"/>
    <geom name="floor_west" class="static" type="box" material="floor" pos="-11.5 0 -0.05" size="14.5 18 0.05"/>
    <geom name="floor_east" class="static" type="box" material="floor" pos="24.5 0 -0.05" size="1.5 18 0.05"/>
    <geom name="floor_south" class="static" type="box" material="floor" pos="13 -12.75 -0.05" size="10 5.25 0.05"/>
    <geom name="floor_north" class="static" type="box" material="floor" pos="13 12.75 -0.05" size="10 5.25 0.05"/>
  </worldbody>
</mujoco>
