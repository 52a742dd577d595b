"""Dynamic: the hall with three people walking their own loops (seed Table 3.2, Fig. 3.5b).

"Three human agents in different locations [...] followed predefined paths, creating
intermittent occlusion and feature tracking interference." Each loop crosses the robot's route
in view of the LiDAR: one across the central aisle at x ~ -10, one across the east aisle at the
east end of the central aisle, one along the south wall across the aisles x = -12 and x = -4.
They walk at the seed's 0.8 m/s; the mocap bodies ``pedestrian_0..2`` are in
``assets/add_dynamic.xml``.

The lap (291.4 m; Table 3.2: 567 m in two laps) is the Static lap with the central lanes at
y = +-1.5 and deeper dips (to y = 3.5 in the north band, y = -3.5 once in the south band).
"""

from __future__ import annotations

from .base import PedestrianLoop, ScenarioSpec
from .hall_routes import hall_lap

ROUTE = hall_lap(out_y=-1.5, back_y=1.5, turn_x=17.5, north_dips=(3.5, 3.5), south_dips=(7.1, 3.5))

PEDESTRIANS = (
    # across the central aisle between the pillars at x = -8 and the aisle x = -12
    PedestrianLoop(waypoints=((-10.5, -4.8), (-10.5, 4.8), (-9.5, 4.8), (-9.5, -4.8))),
    # around the east end of the central aisle, across the east aisle x = 20
    PedestrianLoop(waypoints=((18.7, -4.5), (22.8, -4.5), (22.8, 4.5), (18.7, 4.5)), phase_m=6.0),
    # along the south wall past the south door, across the aisles x = -12 and x = -4
    PedestrianLoop(
        waypoints=((-14.5, -13.2), (-1.5, -13.2), (-1.5, -15.1), (-14.5, -15.1)), phase_m=10.0
    ),
)

SPEC = ScenarioSpec(
    name="Dynamic",
    scene="scene_dynamic.xml",
    description=(
        "Introduces walking people in the environment to evaluate the algorithm's robustness "
        "to dynamic objects (seed Table 3.2, Fig. 3.5b)."
    ),
    route=ROUTE,
    table_duration_s=765.72,
    table_distance_m=567.0,
    pedestrians=PEDESTRIANS,
)
