<!-- The hall floor: a finite plane covering the hall (x -26..26, y -18..18), z = 0. -->
<mujoco>
  <worldbody>
    <geom name="floor" class="static" type="plane" pos="0 0 0" size="26 18 0.1" material="floor"/>
  </worldbody>
</mujoco>
