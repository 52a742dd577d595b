"""Ramp15: a 15 deg ramp on the robot's main path, driven up and down (seed Table 3.2, Fig. 3.6a).

"A 15-degree ramp was added as a sloped plane [...] placed on the main navigation path of the
robot. The robot ascended and descended this ramp during the sequence". The ramp
(``assets/add_ramp15.xml``: ``ramp_up``, ``ramp_deck``, ``ramp_down``) lies on the central
aisle's eastbound lane y = -2.5, heading +x: foot at x = -3.553, deck 0.55 m high from
x = -1.5 to 1.5, far foot at x = 3.553, 2.5 m wide, friction 0.8.

The lap (276.0 m; Table 3.2: 540 m in two laps) is the Static lap with the westbound lane at
y = 2.0 and one dip to y = 4.0; it goes up, over the deck and down once per lap, with more than
12 m of straight before the foot and 13 m after the far foot.
"""

from __future__ import annotations

import math

from .base import ScenarioSpec
from .hall_routes import hall_lap

SLOPE_DEG = 15.0
DECK_HEIGHT = 0.55  # m, top of the deck
DECK_LENGTH = 3.0  # m, along the axis, centred on x = DECK_CENTER_X
DECK_CENTER_X = 0.0
AXIS_Y = -2.5  # the ramp's centre line (heading +x)
WIDTH = 2.5
FOOT_X = DECK_CENTER_X - DECK_LENGTH / 2 - DECK_HEIGHT / math.tan(math.radians(SLOPE_DEG))
FAR_FOOT_X = 2 * DECK_CENTER_X - FOOT_X

ROUTE = hall_lap(out_y=-2.5, back_y=2.0, turn_x=17.5, north_dips=(4.0, 7.1), south_dips=(7.1, 7.1))

SPEC = ScenarioSpec(
    name="Ramp15",
    scene="scene_ramp15.xml",
    description=(
        "Features a 15 deg ramp that the robot ascends and descends during the sequence, "
        "introducing non-planar motion with vertical displacement and pitch rotation "
        "(seed Table 3.2, Fig. 3.6a)."
    ),
    route=ROUTE,
    table_duration_s=713.49,
    table_distance_m=540.0,
    extra={
        "ramp_slope_deg": SLOPE_DEG,
        "ramp_heading_deg": 0.0,
        "ramp_axis_start": (FOOT_X, AXIS_Y),  # the foot of the up-slope, on the centre line
        "foot_x": FOOT_X,
        "far_foot_x": FAR_FOOT_X,
        "deck_x_range": (DECK_CENTER_X - DECK_LENGTH / 2, DECK_CENTER_X + DECK_LENGTH / 2),
        "deck_height": DECK_HEIGHT,
        "ramp_width": WIDTH,
        "ramp_friction": 0.8,
        "ramp_geoms": ("ramp_up", "ramp_deck", "ramp_down"),
        "drive_over_prefix": "ramp_",  # route clearance ignores the geoms the lap drives over
    },
)
