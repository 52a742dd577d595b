<!-- Dynamic: three walking people as kinematic (mocap) bodies; the env moves them along the
     scenario's PedestrianLoop waypoints at 0.8 m/s and turns them to face where they walk.
     A person is a capsule (torso and legs, radius 0.2 m, 0 .. 1.55 m) and a head sphere
     (top at 1.75 m). Group 2 (dynamic: the LiDAR casts them with MuJoCo's ray functions), no
     collisions. Start positions are the loops' first waypoints; reset places them anyway. -->
<mujoco>
  <worldbody>
    <body name="pedestrian_0" mocap="true" pos="-10.5 -4.8 0">
      <geom name="pedestrian_0_body" type="capsule" fromto="0 0 0.2 0 0 1.35" size="0.2" group="2" contype="0" conaffinity="0" material="person"/>
      <geom name="pedestrian_0_head" type="sphere" pos="0 0 1.64" size="0.11" group="2" contype="0" conaffinity="0" material="person"/>
    </body>
    <body name="pedestrian_1" mocap="true" pos="18 -4.5 0">
      <geom name="pedestrian_1_body" type="capsule" fromto="0 0 0.2 0 0 1.35" size="0.2" group="2" contype="0" conaffinity="0" material="person"/>
      <geom name="pedestrian_1_head" type="sphere" pos="0 0 1.64" size="0.11" group="2" contype="0" conaffinity="0" material="person"/>
    </body>
    <body name="pedestrian_2" mocap="true" pos="-14.5 -13.2 0">
      <geom name="pedestrian_2_body" type="capsule" fromto="0 0 0.2 0 0 1.35" size="0.2" group="2" contype="0" conaffinity="0" material="person"/>
      <geom name="pedestrian_2_head" type="sphere" pos="0 0 1.64" size="0.11" group="2" contype="0" conaffinity="0" material="person"/>
    </body>
  </worldbody>
</mujoco>
