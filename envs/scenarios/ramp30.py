"""Ramp30: a 30 deg ramp the robot tries and fails to climb (seed Table 3.2, Fig. 3.6b).

"The robot failed to climb fully, resulting in wheel slippage due to the steep incline". Same
layout as Ramp15 with 30 deg slopes (``assets/add_ramp30.xml``): foot at x = -2.453 on the
eastbound lane y = -2.5, deck 0.55 m high from x = -1.5 to 1.5, far foot at x = 2.453.
Whether the robot gets up is left to the physics (front-wheel drive, ~87 kg, centre of mass
behind the drive axle, friction 0.8 on the ramp): nothing here forces the failure.

The route heads straight up the ramp's axis from the approach waypoint 3 m before the foot to
the attempt waypoint on the deck (``attempts``). The driver gives up when it stops making
progress, reverses to the approach waypoint and takes the detour north of the ramp (y = 0),
rejoining the lane 4 m past the far foot. Lap length 297.1 m (Table 3.2: 583 m in two laps),
counting the attempt as 2 x 2.8 m of driving, as measured with the RouteFollower: from the
approach waypoint up to where the wheels spin (~0.6 m up the slope) and back.
"""

from __future__ import annotations

import math

from .base import ScenarioSpec
from .hall_routes import hall_lap

SLOPE_DEG = 30.0
DECK_HEIGHT = 0.55
DECK_LENGTH = 3.0
DECK_CENTER_X = 0.0
AXIS_Y = -2.5
WIDTH = 2.5
FOOT_X = DECK_CENTER_X - DECK_LENGTH / 2 - DECK_HEIGHT / math.tan(math.radians(SLOPE_DEG))
FAR_FOOT_X = 2 * DECK_CENTER_X - FOOT_X
APPROACH_M = 3.0  # the approach waypoint lies this far before the foot, on the axis
ATTEMPT_SPUR_M = 2.8  # metres driven from the approach waypoint towards the deck, each way

# the eastbound run: approach, the attempt, and the detour north of the ramp back onto the lane
ATTEMPT_AND_DETOUR = (
    (-16.0, AXIS_Y),
    (FOOT_X - APPROACH_M, AXIS_Y),  # 1: approach, straight on the ramp's axis
    (DECK_CENTER_X, AXIS_Y),  # 2: attempt waypoint on the deck (never reached)
    (-3.5, 0.0),
    (3.5, 0.0),
    (6.5, AXIS_Y),
)
# the south serpentine's east loop rises only to y = -4.0, east of the ramp
ROUTE = hall_lap(
    out_y=AXIS_Y,
    back_y=2.0,
    turn_x=18.0,
    north_dips=(4.0, 4.0),
    south_dips=(4.0, 7.1),
    central=ATTEMPT_AND_DETOUR,
)

SPEC = ScenarioSpec(
    name="Ramp30",
    scene="scene_ramp30.xml",
    description=(
        "Includes a 30 deg ramp. The robot attempts to ascend but fails, causing wheel "
        "slippage, a challenge for odometry-reliant SLAM methods (seed Table 3.2, Fig. 3.6b)."
    ),
    route=ROUTE,
    table_duration_s=802.21,
    table_distance_m=583.0,
    attempts=(2,),
    extra={
        "ramp_slope_deg": SLOPE_DEG,
        "ramp_heading_deg": 0.0,
        "ramp_axis_start": (FOOT_X, AXIS_Y),
        "foot_x": FOOT_X,
        "far_foot_x": FAR_FOOT_X,
        "deck_x_range": (DECK_CENTER_X - DECK_LENGTH / 2, DECK_CENTER_X + DECK_LENGTH / 2),
        "deck_height": DECK_HEIGHT,
        "ramp_width": WIDTH,
        "ramp_friction": 0.8,
        "ramp_geoms": ("ramp_up", "ramp_deck", "ramp_down"),
        "approach_waypoint": 1,
        "approach_m": APPROACH_M,
        "attempt_spur_m": ATTEMPT_SPUR_M,
        "drive_over_prefix": "ramp_",
    },
)
