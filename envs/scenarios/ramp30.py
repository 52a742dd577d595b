"""Ramp30: a 30 deg ramp the robot tries and fails to climb (seed Table 3.2, Fig. 3.6b).

"The robot failed to climb fully, resulting in wheel slippage due to the steep incline". Same
layout as Ramp15 with 30 deg slopes (``assets/add_ramp30.xml``, :mod:`.ramp_geometry`): foot at
x = -2.453 on the eastbound lane y = -2.5, deck 0.55 m high from x = -1.5 to 1.5, far foot at
x = 2.453. Whether the robot gets up is left to the physics (front-wheel drive, ~87 kg, centre
of mass behind the drive axle, friction 0.8 on the ramp): nothing here forces the failure.

The route heads straight up the ramp's axis from the approach waypoint 3 m before the foot to
the attempt waypoint on the deck (``attempts``). The driver gives up when it stops making
progress, reverses to the approach waypoint and takes the detour north of the ramp (y = 0,
``detours``), rejoining the lane 4 m past the far foot. Lap length 297.1 m (Table 3.2: 583 m
in two laps), counting the attempt as 2 x 2.8 m of driving, as measured with the RouteFollower:
from the approach waypoint up to where the wheels spin (~0.6 m up the slope) and back. Should
the robot make it onto the deck, it drives on down the far slope to the rejoin waypoint and
skips the detour.

:func:`with_slope` is the scenario with another slope (``ramp_angle``, 5 to 40 deg): the
approach, the detour's corners and the rejoin waypoint move with the feet (the same distances
from them), and where the far foot lies beyond x = 3 m (slopes under ~20 deg) the south
serpentine's east loop dips to the pillar lane (y = -7.1) instead of y = -4.0, to stay 1 m off
the ramp.
"""

from __future__ import annotations

import dataclasses

from .base import ScenarioSpec
from .hall_routes import hall_lap
from .ramp_geometry import AXIS_Y, DECK_CENTER_X, foot_x, ramp_extra

SLOPE_DEG = 30.0
FOOT_X = foot_x(SLOPE_DEG)
FAR_FOOT_X = 2 * DECK_CENTER_X - FOOT_X
APPROACH_M = 3.0  # the approach waypoint lies this far before the foot, on the axis
ATTEMPT_SPUR_M = 2.8  # metres driven from the approach waypoint towards the deck, each way
#: the south serpentine's east loop rises to y = -4.0 only while the far foot stays west of this
SOUTH_DIP_FAR_FOOT_MAX_X = 3.0


def _eastbound(slope_deg: float) -> tuple[tuple[float, float], ...]:
    """The eastbound run: approach, the attempt, the detour north of the ramp, the rejoin."""
    shift = foot_x(slope_deg) - FOOT_X  # 0.0 at 30 deg: the waypoints below as they were
    return (
        (-16.0, AXIS_Y),
        (foot_x(slope_deg) - APPROACH_M, AXIS_Y),  # 1: approach, straight on the ramp's axis
        (DECK_CENTER_X, AXIS_Y),  # 2: attempt waypoint on the deck
        (-3.5 + shift, 0.0),  # 3, 4: the detour, driven only after a failed attempt
        (3.5 - shift, 0.0),
        (6.5 - shift, AXIS_Y),  # 5: back on the lane, 4.05 m past the far foot
    )


def _route(slope_deg: float) -> tuple[tuple[float, float], ...]:
    far_foot = 2 * DECK_CENTER_X - foot_x(slope_deg)
    east_dip = 4.0 if far_foot <= SOUTH_DIP_FAR_FOOT_MAX_X else 7.1
    return hall_lap(
        out_y=AXIS_Y,
        back_y=2.0,
        turn_x=18.0,
        north_dips=(4.0, 4.0),
        south_dips=(east_dip, 7.1),
        central=_eastbound(slope_deg),
    )


def _extra(slope_deg: float) -> dict:
    return {
        **ramp_extra(slope_deg),
        "approach_waypoint": 1,
        "approach_m": APPROACH_M,
        "attempt_spur_m": ATTEMPT_SPUR_M,
    }


ROUTE = _route(SLOPE_DEG)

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
    detours=(3, 4),
    extra=_extra(SLOPE_DEG),
)


def with_slope(slope_deg: float) -> ScenarioSpec:
    """Ramp30 with a ramp of ``slope_deg`` degrees (checked by ``slamgym.envs.conditions``)."""
    slope = float(slope_deg)
    return dataclasses.replace(SPEC, route=_route(slope), extra=_extra(slope))
