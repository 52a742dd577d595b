"""Dynamic: the hall with three people walking their own loops (seed Table 3.2, Fig. 3.5b).

"Three human agents in different locations [...] followed predefined paths, creating
intermittent occlusion and feature tracking interference." Each loop crosses the robot's route
in view of the LiDAR: one across the central aisle at x ~ -10, one across the east aisle at the
east end of the central aisle, one along the south wall across the aisles x = -12 and x = -4.
They walk at the seed's 0.8 m/s; the mocap bodies ``pedestrian_0..2`` are in
``assets/add_dynamic.xml``.

The lap (291.4 m; Table 3.2: 567 m in two laps) is the Static lap with the central lanes at
y = +-1.5 and deeper dips (to y = 3.5 in the north band, y = -3.5 once in the south band).

:func:`with_people` is the scenario with another number of walkers (``pedestrians``, 0 to 8:
the first n of ``PEDESTRIANS`` then ``MORE_PEDESTRIANS``, bodies added or removed like
``pedestrian_0``'s) or another walking speed (``pedestrian_speed``, m/s, every walker).
"""

from __future__ import annotations

import dataclasses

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
#: the walkers a scene with more than three people adds, in this order; each crosses the lap
#: and keeps 0.3 m off the furniture, like the three above
MORE_PEDESTRIANS = (
    # around the west end of the central aisle, across the west aisle x = -20
    PedestrianLoop(
        waypoints=((-22.8, -4.5), (-18.7, -4.5), (-18.7, 4.5), (-22.8, 4.5)), phase_m=3.0
    ),
    # across the central aisle between the pillars at x = 0 and x = 8
    PedestrianLoop(waypoints=((2.5, -4.8), (2.5, 4.8), (3.5, 4.8), (3.5, -4.8)), phase_m=5.0),
    # along the north wall, across the aisles x = 4 and x = 12
    PedestrianLoop(waypoints=((1.5, 13.2), (14.5, 13.2), (14.5, 15.1), (1.5, 15.1)), phase_m=8.0),
    # along the south wall, across the aisles x = 4 and x = 12
    PedestrianLoop(
        waypoints=((1.5, -13.2), (14.5, -13.2), (14.5, -15.1), (1.5, -15.1)), phase_m=2.0
    ),
    # along the north wall, across the aisles x = -12 and x = -4
    PedestrianLoop(
        waypoints=((-14.5, 13.2), (-1.5, 13.2), (-1.5, 15.1), (-14.5, 15.1)), phase_m=12.0
    ),
)
MAX_PEDESTRIANS = len(PEDESTRIANS) + len(MORE_PEDESTRIANS)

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


def with_people(count: int | None = None, speed: float | None = None) -> ScenarioSpec:
    """Dynamic with the first ``count`` walkers, each at ``speed`` m/s (None: as they are;
    checked by ``slamgym.envs.conditions``)."""
    loops = (PEDESTRIANS + MORE_PEDESTRIANS)[: len(PEDESTRIANS) if count is None else count]
    if speed is not None:
        loops = tuple(dataclasses.replace(loop, speed=float(speed)) for loop in loops)
    return dataclasses.replace(SPEC, pedestrians=loops)
