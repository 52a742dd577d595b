"""Static: the unmodified iiLab-like hall, the baseline sequence (seed Table 3.2, Fig. 3.5a).

The lap (270.8 m; Table 3.2: 530 m in two laps) drives the central aisle out and back, then a
serpentine through the six vertical aisles of the north band (racks, machine tools), the long
east aisle, and a serpentine through the south band (robot cell, benches) back to the start.
Lanes (see ``assets/hall.xml``): north y = 14.3, pillar lanes y = +-7.1, south y = -14.3,
vertical aisles x = -20, -12, -4, 4, 12, 20; the central aisle is free for |y| <= 5.25.
"""

from __future__ import annotations

from .base import ScenarioSpec

ROUTE = (
    # central aisle: east along y = -2.5, U-turn, west along y = +2.5
    (-16.0, -2.5),
    (18.0, -2.5),
    (18.0, 2.5),
    (-20.0, 2.5),
    # north serpentine, west to east: up x = -20, dips to the pillar lane y = 7.1
    (-20.0, 14.3),
    (-12.0, 14.3),
    (-12.0, 7.1),
    (-4.0, 7.1),
    (-4.0, 14.3),
    (4.0, 14.3),
    (4.0, 7.1),
    (12.0, 7.1),
    (12.0, 14.3),
    (20.0, 14.3),
    # the east aisle x = 20 straight down to the south lane
    (20.0, -14.3),
    # south serpentine, east to west: rises to the pillar lane y = -7.1
    (12.0, -14.3),
    (12.0, -7.1),
    (4.0, -7.1),
    (4.0, -14.3),
    (-4.0, -14.3),
    (-4.0, -7.1),
    (-12.0, -7.1),
    (-12.0, -14.3),
    (-20.0, -14.3),
    # up x = -20 back into the central aisle
    (-20.0, -2.5),
)

SPEC = ScenarioSpec(
    name="Static",
    scene="scene_static.xml",
    description=(
        "Baseline sequence capturing a typical environment without additional challenges "
        "(seed Table 3.2, Fig. 3.5a)."
    ),
    route=ROUTE,
    table_duration_s=705.77,
    table_distance_m=530.0,
)
