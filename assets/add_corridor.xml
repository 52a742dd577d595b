<!-- Symmetric corridor: two mirrored walls along the central aisle, forming a 3.4 m wide,
     25 m long, 2.8 m high corridor with its centre line at y = 0 (x -12.5..12.5).
     Everything on the north side (name suffix _n) has a twin on the south side (_s) at the
     mirrored position (x, -y, z) with the same size: the inner faces (y = +-1.7) are plain, the
     buttresses stand on the outer faces only. Tests compare the twins geom by geom. -->
<mujoco>
  <worldbody>
    <geom name="corridor_wall_n" class="static" type="box" material="corridor_wall" pos="0 1.8 1.4" size="12.5 0.1 1.4"/>
    <geom name="corridor_wall_s" class="static" type="box" material="corridor_wall" pos="0 -1.8 1.4" size="12.5 0.1 1.4"/>
    <geom name="corridor_buttress_n_0" class="static" type="box" material="corridor_wall" pos="-12.35 2.025 1.4" size="0.15 0.125 1.4"/>
    <geom name="corridor_buttress_s_0" class="static" type="box" material="corridor_wall" pos="-12.35 -2.025 1.4" size="0.15 0.125 1.4"/>
    <geom name="corridor_buttress_n_1" class="static" type="box" material="corridor_wall" pos="-6.25 2.025 1.4" size="0.15 0.125 1.4"/>
    <geom name="corridor_buttress_s_1" class="static" type="box" material="corridor_wall" pos="-6.25 -2.025 1.4" size="0.15 0.125 1.4"/>
    <geom name="corridor_buttress_n_2" class="static" type="box" material="corridor_wall" pos="0 2.025 1.4" size="0.15 0.125 1.4"/>
    <geom name="corridor_buttress_s_2" class="static" type="box" material="corridor_wall" pos="0 -2.025 1.4" size="0.15 0.125 1.4"/>
    <geom name="corridor_buttress_n_3" class="static" type="box" material="corridor_wall" pos="6.25 2.025 1.4" size="0.15 0.125 1.4"/>
    <geom name="corridor_buttress_s_3" class="static" type="box" material="corridor_wall" pos="6.25 -2.025 1.4" size="0.15 0.125 1.4"/>
    <geom name="corridor_buttress_n_4" class="static" type="box" material="corridor_wall" pos="12.35 2.025 1.4" size="0.15 0.125 1.4"/>
    <geom name="corridor_buttress_s_4" class="static" type="box" material="corridor_wall" pos="12.35 -2.025 1.4" size="0.15 0.125 1.4"/>
  </worldbody>
</mujoco>
