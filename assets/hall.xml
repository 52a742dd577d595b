<!-- iiLab-like industrial hall, 48 m x 32 m inside (x -24..24 east, y -16..16 north), 6 m high.
     Every static geom is a box (the floor a finite plane) of class "static" (group 0), all in the
     worldbody, so the LiDAR's Embree caster meshes the hall exactly. Layout:
       * pillars on lines x = -16, -8, 0, 8, 16 at y = +-5.5, pilasters on the walls every 8 m;
       * central aisle y -5.25..5.25 (the "central corridor" of the symmetric-corridor scenario);
       * north band y 8.5..12.6: shelving racks (west, x < 1.2), machine tools (east);
       * south band y -12.6..-8.5: site office, assembly benches (west), robot cell, pallets (east);
       * free lanes: north y = 14.3, south y = -14.3, pillar lanes y = +-7.1, vertical aisles at
         x = -20, -12, -4, 4, 12, 20 (all >= 1.3 m from any obstacle);
       * doorways: west gate (y -2..2), south gate (x 9..13), south door, north door, east door.
     228 geoms: keep the hall well under ~300, the LiDAR meshes every one of them. -->
<mujoco>
  <worldbody>
    <!-- floor (finite plane covering the hall) and ceiling slab with roof beams -->
    <!-- the floor is in floor.xml (a plane), or tiled around the slippery zone in add_slippery.xml -->
    <geom name="ceiling" class="static" type="box" pos="0 0 6.1" size="24.3 16.3 0.1" material="ceiling"/>
    <geom name="roof_beam_0" class="static" type="box" pos="-16 0 5.7" size="0.15 16 0.3" material="steel"/>
    <geom name="roof_beam_1" class="static" type="box" pos="-8 0 5.7" size="0.15 16 0.3" material="steel"/>
    <geom name="roof_beam_2" class="static" type="box" pos="0 0 5.7" size="0.15 16 0.3" material="steel"/>
    <geom name="roof_beam_3" class="static" type="box" pos="8 0 5.7" size="0.15 16 0.3" material="steel"/>
    <geom name="roof_beam_4" class="static" type="box" pos="16 0 5.7" size="0.15 16 0.3" material="steel"/>
    <geom name="roof_girder_0" class="static" type="box" pos="0 -5.5 5.775" size="24 0.12 0.225" material="steel"/>
    <geom name="roof_girder_1" class="static" type="box" pos="0 5.5 5.775" size="24 0.12 0.225" material="steel"/>

    <!-- outer walls (0.3 m thick, 6 m high); doorways are gaps with a lintel above -->
    <geom name="wall_south_0" class="static" type="box" pos="-18.45 -16.15 3" size="5.85 0.15 3" material="wall"/>
    <geom name="wall_south_1" class="static" type="box" pos="-1.2 -16.15 3" size="10.2 0.15 3" material="wall"/>
    <geom name="wall_south_2" class="static" type="box" pos="18.65 -16.15 3" size="5.65 0.15 3" material="wall"/>
    <geom name="wall_south_lintel_door" class="static" type="box" pos="-12 -16.15 4.1" size="0.6 0.15 1.9" material="wall"/>
    <geom name="wall_south_lintel_gate" class="static" type="box" pos="11 -16.15 5.25" size="2 0.15 0.75" material="wall"/>
    <geom name="wall_north_0" class="static" type="box" pos="-10.95 16.15 3" size="13.35 0.15 3" material="wall"/>
    <geom name="wall_north_1" class="static" type="box" pos="13.95 16.15 3" size="10.35 0.15 3" material="wall"/>
    <geom name="wall_north_lintel_door" class="static" type="box" pos="3 16.15 4.1" size="0.6 0.15 1.9" material="wall"/>
    <geom name="wall_west_0" class="static" type="box" pos="-24.15 -9 3" size="0.15 7 3" material="wall"/>
    <geom name="wall_west_1" class="static" type="box" pos="-24.15 9 3" size="0.15 7 3" material="wall"/>
    <geom name="wall_west_lintel_gate" class="static" type="box" pos="-24.15 0 5.25" size="0.15 2 0.75" material="wall"/>
    <geom name="wall_east_0" class="static" type="box" pos="24.15 -13.75 3" size="0.15 2.25 3" material="wall"/>
    <geom name="wall_east_1" class="static" type="box" pos="24.15 3.25 3" size="0.15 12.75 3" material="wall"/>
    <geom name="wall_east_lintel_door" class="static" type="box" pos="24.15 -10.5 4.5" size="0.15 1 1.5" material="wall"/>

    <!-- wall pilasters (0.4 x 0.4 m) every 8 m -->
    <geom name="pilaster_s_-16" class="static" type="box" pos="-16 -15.8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_n_-16" class="static" type="box" pos="-16 15.8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_s_-8" class="static" type="box" pos="-8 -15.8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_n_-8" class="static" type="box" pos="-8 15.8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_s_+0" class="static" type="box" pos="0 -15.8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_n_+0" class="static" type="box" pos="0 15.8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_s_+8" class="static" type="box" pos="8 -15.8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_n_+8" class="static" type="box" pos="8 15.8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_s_+16" class="static" type="box" pos="16 -15.8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_n_+16" class="static" type="box" pos="16 15.8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_w_-8" class="static" type="box" pos="-23.8 -8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_e_-8" class="static" type="box" pos="23.8 -8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_w_+8" class="static" type="box" pos="-23.8 8 3" size="0.2 0.2 3" material="pillar"/>
    <geom name="pilaster_e_+8" class="static" type="box" pos="23.8 8 3" size="0.2 0.2 3" material="pillar"/>

    <!-- concrete pillars (0.5 x 0.5 m) on an 8 m x 11 m grid -->
    <geom name="pillar_-16_s" class="static" type="box" pos="-16 -5.5 3" size="0.25 0.25 3" material="pillar"/>
    <geom name="pillar_-16_n" class="static" type="box" pos="-16 5.5 3" size="0.25 0.25 3" material="pillar"/>
    <geom name="pillar_-8_s" class="static" type="box" pos="-8 -5.5 3" size="0.25 0.25 3" material="pillar"/>
    <geom name="pillar_-8_n" class="static" type="box" pos="-8 5.5 3" size="0.25 0.25 3" material="pillar"/>
    <geom name="pillar_+0_s" class="static" type="box" pos="0 -5.5 3" size="0.25 0.25 3" material="pillar"/>
    <geom name="pillar_+0_n" class="static" type="box" pos="0 5.5 3" size="0.25 0.25 3" material="pillar"/>
    <geom name="pillar_+8_s" class="static" type="box" pos="8 -5.5 3" size="0.25 0.25 3" material="pillar"/>
    <geom name="pillar_+8_n" class="static" type="box" pos="8 5.5 3" size="0.25 0.25 3" material="pillar"/>
    <geom name="pillar_+16_s" class="static" type="box" pos="16 -5.5 3" size="0.25 0.25 3" material="pillar"/>
    <geom name="pillar_+16_n" class="static" type="box" pos="16 5.5 3" size="0.25 0.25 3" material="pillar"/>

    <!-- shelving rack rack_w: single-deep, x -23.4..-22.3, y 8.5..12.6, uprights + beams + loads -->
    <geom class="static" type="box" pos="-23.36 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-22.34 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-23.36 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-22.34 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-23.36 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-22.34 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-23.36 10.55 1.45" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-22.34 10.55 1.45" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-23.36 10.55 2.9" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-22.34 10.55 2.9" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-23.36 10.55 4.35" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-22.34 10.55 4.35" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-22.85 9.525 0.475" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="-22.85 11.575 1.985" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="-22.85 9.525 3.435" size="0.45 0.875 0.475" material="load"/>

    <!-- shelving rack rack_b: double-deep, x -17.2..-14.8, y 8.5..12.6, uprights + beams + loads -->
    <geom class="static" type="box" pos="-17.16 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-16.14 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-15.86 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-14.84 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-17.16 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-16.14 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-15.86 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-14.84 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-17.16 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-16.14 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-15.86 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-14.84 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-17.16 10.55 1.45" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-16 10.55 1.45" size="0.18 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-14.84 10.55 1.45" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-17.16 10.55 2.9" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-16 10.55 2.9" size="0.18 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-14.84 10.55 2.9" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-17.16 10.55 4.35" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-16 10.55 4.35" size="0.18 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-14.84 10.55 4.35" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-16.65 9.525 0.475" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="-16.65 11.575 1.985" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="-15.35 11.575 0.475" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="-15.35 9.525 3.435" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="-16.65 9.525 4.76" size="0.45 0.875 0.35" material="load"/>
    <geom class="static" type="box" pos="-15.35 11.575 3.435" size="0.45 0.875 0.475" material="load"/>

    <!-- shelving rack rack_d: double-deep, x -9.2..-6.8, y 8.5..12.6, uprights + beams + loads -->
    <geom class="static" type="box" pos="-9.16 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-8.14 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-7.86 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-6.84 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-9.16 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-8.14 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-7.86 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-6.84 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-9.16 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-8.14 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-7.86 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-6.84 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-9.16 10.55 1.45" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-8 10.55 1.45" size="0.18 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-6.84 10.55 1.45" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-9.16 10.55 2.9" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-8 10.55 2.9" size="0.18 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-6.84 10.55 2.9" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-9.16 10.55 4.35" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-8 10.55 4.35" size="0.18 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-6.84 10.55 4.35" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-8.65 11.575 0.475" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="-7.35 9.525 0.475" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="-8.65 9.525 1.985" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="-7.35 11.575 1.985" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="-8.65 11.575 4.76" size="0.45 0.875 0.35" material="load"/>

    <!-- shelving rack rack_f: double-deep, x -1.2..1.2, y 8.5..12.6, uprights + beams + loads -->
    <geom class="static" type="box" pos="-1.16 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-0.14 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="0.14 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="1.16 8.54 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-1.16 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-0.14 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="0.14 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="1.16 10.55 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-1.16 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-0.14 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="0.14 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="1.16 12.56 2.25" size="0.04 0.04 2.25" material="rack"/>
    <geom class="static" type="box" pos="-1.16 10.55 1.45" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="0 10.55 1.45" size="0.18 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="1.16 10.55 1.45" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-1.16 10.55 2.9" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="0 10.55 2.9" size="0.18 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="1.16 10.55 2.9" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-1.16 10.55 4.35" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="0 10.55 4.35" size="0.18 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="1.16 10.55 4.35" size="0.04 2.05 0.06" material="rack_beam"/>
    <geom class="static" type="box" pos="-0.65 9.525 0.475" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="0.65 11.575 0.475" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="-0.65 11.575 3.435" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="0.65 9.525 1.985" size="0.45 0.875 0.475" material="load"/>
    <geom class="static" type="box" pos="0.65 11.575 4.76" size="0.45 0.875 0.35" material="load"/>
    <geom class="static" type="box" pos="-0.65 9.525 3.435" size="0.45 0.875 0.475" material="load"/>

    <!-- machine tools (north-east): body, hood, control cabinet, chip conveyor -->
    <geom name="cnc_mill_body" class="static" type="box" pos="8 10.1 1.15" size="1.8 1.4 1.15" material="machine"/>
    <geom name="cnc_mill_hood" class="static" type="box" pos="8 10.1 2.575" size="1.3 1 0.275" material="machine"/>
    <geom name="cnc_mill_cabinet" class="static" type="box" pos="10.15 11 1" size="0.35 0.5 1" material="cabinet"/>
    <geom name="cnc_mill_conveyor" class="static" type="box" pos="8 11.95 0.45" size="1.2 0.45 0.45" material="steel"/>
    <geom name="cnc_mill_door_frame" class="static" type="box" pos="8 8.625 1.3" size="0.8 0.075 0.7" material="steel"/>
    <geom name="lathe_body" class="static" type="box" pos="16 10.1 0.95" size="2 1.1 0.95" material="machine"/>
    <geom name="lathe_hood" class="static" type="box" pos="15.9 10.1 2.2" size="1.5 0.8 0.3" material="machine"/>
    <geom name="lathe_cabinet" class="static" type="box" pos="13.75 10.7 0.95" size="0.25 0.5 0.95" material="cabinet"/>
    <geom name="lathe_conveyor" class="static" type="box" pos="16.1 11.65 0.425" size="1.5 0.45 0.425" material="steel"/>
    <geom name="lathe_bar_feeder" class="static" type="box" pos="18.35 10 0.55" size="0.35 0.4 0.55" material="steel"/>

    <!-- electrical cabinets along the east wall -->
    <geom name="cabinet_e_0" class="static" type="box" pos="23.25 9.5 1.1" size="0.35 0.5 1.1" material="cabinet"/>
    <geom name="cabinet_e_1" class="static" type="box" pos="23.25 10.5 1" size="0.35 0.5 1" material="cabinet"/>
    <geom name="cabinet_e_2" class="static" type="box" pos="23.25 11.5 1.1" size="0.35 0.5 1.1" material="cabinet"/>
    <geom name="cable_tray_e" class="static" type="box" pos="23.45 10.5 2.275" size="0.15 1.5 0.075" material="steel"/>

    <!-- site office against the west wall (with a mezzanine railing on its roof) -->
    <geom name="office" class="static" type="box" pos="-22.75 -10.4 1.5" size="1.25 2.4 1.5" material="office"/>
    <geom name="office_railing_e" class="static" type="box" pos="-21.55 -10.4 3.525" size="0.05 2.4 0.525" material="steel"/>
    <geom name="office_railing_n" class="static" type="box" pos="-22.75 -8.05 3.525" size="1.25 0.05 0.525" material="steel"/>

    <!-- assembly benches (south-west), back-to-back pairs with tool boards, tool trolleys -->
    <geom name="bench_0n_top" class="static" type="box" pos="-16 -9.2 0.88" size="1 0.4 0.02" material="bench"/>
    <geom class="static" type="box" pos="-16.975 -9.2 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="-15.025 -9.2 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="-16 -9.58 1.35" size="1 0.02 0.45" material="steel"/>
    <geom name="bench_0s_top" class="static" type="box" pos="-16 -10 0.88" size="1 0.4 0.02" material="bench"/>
    <geom class="static" type="box" pos="-16.975 -10 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="-15.025 -10 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="-16 -9.62 1.35" size="1 0.02 0.45" material="steel"/>
    <geom name="trolley_0" class="static" type="box" pos="-14.4 -12.1 0.5" size="0.3 0.3 0.5" material="cabinet"/>
    <geom name="parts_shelf_0" class="static" type="box" pos="-16.3 -12.35 0.8" size="0.9 0.25 0.8" material="rack"/>
    <geom name="bench_1n_top" class="static" type="box" pos="-8 -9.2 0.88" size="1 0.4 0.02" material="bench"/>
    <geom class="static" type="box" pos="-8.975 -9.2 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="-7.025 -9.2 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="-8 -9.58 1.35" size="1 0.02 0.45" material="steel"/>
    <geom name="bench_1s_top" class="static" type="box" pos="-8 -10 0.88" size="1 0.4 0.02" material="bench"/>
    <geom class="static" type="box" pos="-8.975 -10 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="-7.025 -10 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="-8 -9.62 1.35" size="1 0.02 0.45" material="steel"/>
    <geom name="trolley_1" class="static" type="box" pos="-6.4 -12.1 0.5" size="0.3 0.3 0.5" material="cabinet"/>
    <geom name="parts_shelf_1" class="static" type="box" pos="-8.3 -12.35 0.8" size="0.9 0.25 0.8" material="rack"/>
    <geom name="bench_2n_top" class="static" type="box" pos="0 -9.2 0.88" size="1 0.4 0.02" material="bench"/>
    <geom class="static" type="box" pos="-0.975 -9.2 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="0.975 -9.2 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="0 -9.58 1.35" size="1 0.02 0.45" material="steel"/>
    <geom name="bench_2s_top" class="static" type="box" pos="0 -10 0.88" size="1 0.4 0.02" material="bench"/>
    <geom class="static" type="box" pos="-0.975 -10 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="0.975 -10 0.43" size="0.025 0.35 0.43" material="bench"/>
    <geom class="static" type="box" pos="0 -9.62 1.35" size="1 0.02 0.45" material="steel"/>
    <geom name="trolley_2" class="static" type="box" pos="1.6 -12.1 0.5" size="0.3 0.3 0.5" material="cabinet"/>
    <geom name="parts_shelf_2" class="static" type="box" pos="-0.3 -12.35 0.8" size="0.9 0.25 0.8" material="rack"/>

    <!-- robot cell (south-east): fence posts and panels, robot, fixture table -->
    <geom class="static" type="box" pos="6 -12.5 1" size="0.05 0.05 1" material="steel"/>
    <geom class="static" type="box" pos="10 -12.5 1" size="0.05 0.05 1" material="steel"/>
    <geom class="static" type="box" pos="6 -8.5 1" size="0.05 0.05 1" material="steel"/>
    <geom class="static" type="box" pos="10 -8.5 1" size="0.05 0.05 1" material="steel"/>
    <geom name="cell_fence_s" class="static" type="box" pos="8 -12.5 1.05" size="2 0.02 0.95" material="fence"/>
    <geom name="cell_fence_w" class="static" type="box" pos="6 -10.5 1.05" size="0.02 2 0.95" material="fence"/>
    <geom name="cell_fence_e" class="static" type="box" pos="10 -10.5 1.05" size="0.02 2 0.95" material="fence"/>
    <geom name="cell_fence_n0" class="static" type="box" pos="6.7 -8.5 1.05" size="0.7 0.02 0.95" material="fence"/>
    <geom name="cell_fence_n1" class="static" type="box" pos="9.3 -8.5 1.05" size="0.7 0.02 0.95" material="fence"/>
    <geom name="cell_robot_base" class="static" type="box" pos="8 -10.8 0.35" size="0.4 0.4 0.35" material="robot_arm"/>
    <geom name="cell_robot_link1" class="static" type="box" pos="8 -10.8 1.1" size="0.2 0.2 0.4" material="robot_arm"/>
    <geom name="cell_robot_link2" class="static" type="box" pos="8.5 -10.8 1.55" size="0.5 0.15 0.15" material="robot_arm"/>
    <geom name="cell_table" class="static" type="box" pos="7 -11 0.425" size="0.4 1 0.425" material="steel"/>

    <!-- pallet storage (south-east): pallets with crates -->
    <geom name="pallet_0" class="static" type="box" pos="14.6 -9 0.075" size="0.8 0.4 0.075" material="pallet"/>
    <geom class="static" type="box" pos="14.6 -9 0.6" size="0.75 0.35 0.45" material="crate"/>
    <geom class="static" type="box" pos="14.6 -9 1.4" size="0.7 0.3 0.35" material="crate"/>
    <geom name="pallet_1" class="static" type="box" pos="16 -9 0.075" size="0.4 0.6 0.075" material="pallet"/>
    <geom class="static" type="box" pos="16 -9 0.7" size="0.35 0.55 0.55" material="crate"/>
    <geom name="pallet_2" class="static" type="box" pos="17.4 -9 0.075" size="0.6 0.4 0.075" material="pallet"/>
    <geom class="static" type="box" pos="17.4 -9 0.55" size="0.55 0.35 0.4" material="crate"/>
    <geom class="static" type="box" pos="17.4 -9 1.35" size="0.5 0.3 0.4" material="crate"/>
    <geom name="pallet_3" class="static" type="box" pos="14.6 -11.8 0.075" size="0.4 0.6 0.075" material="pallet"/>
    <geom class="static" type="box" pos="14.6 -11.8 0.65" size="0.35 0.55 0.5" material="crate"/>
    <geom name="pallet_4" class="static" type="box" pos="16.1 -11.8 0.075" size="0.6 0.4 0.075" material="pallet"/>
    <geom class="static" type="box" pos="16.1 -11.8 0.45" size="0.55 0.35 0.3" material="crate"/>
    <geom class="static" type="box" pos="16.1 -11.8 1.2" size="0.5 0.3 0.45" material="crate"/>
    <geom name="pallet_5" class="static" type="box" pos="17.5 -11.9 0.075" size="0.6 0.4 0.075" material="pallet"/>
    <geom class="static" type="box" pos="17.5 -11.9 0.75" size="0.55 0.35 0.6" material="crate"/>
    <geom name="pallet_jack" class="static" type="box" pos="16.1 -10.3 0.1" size="0.5 0.3 0.1" material="steel"/>

    <!-- wall-mounted panels and hose reels (0.25 m deep, 1.0-2.2 m high), storage along the east wall -->
    <geom name="panel_n_0" class="static" type="box" pos="-12 15.875 1.6" size="0.5 0.125 0.6" material="cabinet"/>
    <geom name="panel_n_1" class="static" type="box" pos="-4 15.875 1.6" size="0.5 0.125 0.6" material="cabinet"/>
    <geom name="panel_n_2" class="static" type="box" pos="6 15.875 1.6" size="0.5 0.125 0.6" material="cabinet"/>
    <geom name="panel_n_3" class="static" type="box" pos="12 15.875 1.6" size="0.5 0.125 0.6" material="cabinet"/>
    <geom name="panel_s_0" class="static" type="box" pos="-4 -15.875 1.45" size="0.4 0.125 0.55" material="fence"/>
    <geom name="panel_s_1" class="static" type="box" pos="4 -15.875 1.45" size="0.4 0.125 0.55" material="fence"/>
    <geom name="panel_s_2" class="static" type="box" pos="18 -15.875 1.45" size="0.4 0.125 0.55" material="fence"/>
    <geom name="shelf_e_0" class="static" type="box" pos="23.25 -13.6 1" size="0.35 1 1" material="rack"/>
    <geom name="shelf_e_1" class="static" type="box" pos="23.25 -8 0.8" size="0.35 0.6 0.8" material="rack"/>
    <geom name="dock_bumper_e" class="static" type="box" pos="23.85 -10.5 0.3" size="0.15 0.9 0.2" material="ramp_curb"/>
  </worldbody>
</mujoco>
