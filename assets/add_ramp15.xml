<!-- Ramp 15 deg on the central aisle's eastbound lane (axis y = -2.5, heading +x = 0 deg):
     up-slope, flat deck, down-slope, 2.5 m wide, deck top at z = 0.55 m.
     Derivation (theta = 15 deg, h = 0.55, slab half-thickness t = 0.3):
       run = h / tan(theta) = 2.052628 m, slope length L = h / sin(theta) = 2.125037 m;
       feet at x = -3.552628 and 3.552628, deck edges at x = -1.500000 and 1.500000.
       A slope slab has half-sizes (L/2, width/2, t), is pitched by theta, and its centre is the
       midpoint of its top face moved by t along the inward normal, so its top face runs exactly
       from the floor at the foot to the deck edge at height h (no gap, no step). Its ends dip
       below the floor and into the deck; t >= h cos(theta) / 2 fills the wedge under the slope.
     friction 0.8 (rubber on the ramp's surface); class static keeps group 0 and priority 1. -->
<mujoco>
  <worldbody>
    <geom name="ramp_up" class="static" type="box" material="ramp" friction="0.8 0.005 0.0001"
          pos="-2.448668 -2.5 -0.014778" size="1.062518 1.25 0.3" euler="0 -15 0"/>
    <geom name="ramp_deck" class="static" type="box" material="ramp" friction="0.8 0.005 0.0001"
          pos="0 -2.5 0.275" size="1.5 1.25 0.275"/>
    <geom name="ramp_down" class="static" type="box" material="ramp" friction="0.8 0.005 0.0001"
          pos="2.448668 -2.5 -0.014778" size="1.062518 1.25 0.3" euler="0 15 0"/>
  </worldbody>
</mujoco>
