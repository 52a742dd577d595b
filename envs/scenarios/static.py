"""Static: the unmodified iiLab-like hall, the baseline sequence (seed Table 3.2, Fig. 3.5a).

The lap (270.8 m; Table 3.2: 530 m in two laps) drives the central aisle out and back, then a
serpentine through the six vertical aisles of the north band (racks, machine tools), the long
east aisle, and a serpentine through the south band (robot cell, benches) back to the start.
Lanes (see ``assets/hall.xml``): north y = 14.3, pillar lanes y = +-7.1, south y = -14.3,
vertical aisles x = -20, -12, -4, 4, 12, 20; the central aisle is free for |y| <= 5.25.
"""

from __future__ import annotations

from .base import ScenarioSpec
from .hall_routes import hall_lap

ROUTE = hall_lap(out_y=-2.5, back_y=2.5, turn_x=18.0, north_dips=(7.1, 7.1), south_dips=(7.1, 7.1))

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
