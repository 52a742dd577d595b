"""Ramp15: a 15 deg ramp on the robot's main path, driven up and down (seed Table 3.2, Fig. 3.6a).

"A 15-degree ramp was added as a sloped plane [...] placed on the main navigation path of the
robot. The robot ascended and descended this ramp during the sequence". The ramp
(``assets/add_ramp15.xml``: ``ramp_up``, ``ramp_deck``, ``ramp_down``; geometry in
:mod:`.ramp_geometry`) lies on the central aisle's eastbound lane y = -2.5, heading +x: foot at
x = -3.553, deck 0.55 m high from x = -1.5 to 1.5, far foot at x = 3.553, 2.5 m wide, friction
0.8.

The lap (276.0 m; Table 3.2: 540 m in two laps) is the Static lap with the westbound lane at
y = 2.0 and one dip to y = 4.0; it goes up, over the deck and down once per lap, with more than
12 m of straight before the foot and 13 m after the far foot.

:func:`with_slope` is the scenario with another slope (``ramp_angle``, 5 to 40 deg): the same
lap, the feet further out or closer in (8.2 m of straight before the foot at 5 deg). The driver
has no fallback here: where the robot cannot climb it pushes against the slope until the
episode is truncated (Ramp30's lap gives up and takes a detour instead).
"""

from __future__ import annotations

import dataclasses

from .base import ScenarioSpec
from .hall_routes import hall_lap
from .ramp_geometry import foot_x, ramp_extra

SLOPE_DEG = 15.0
FOOT_X = foot_x(SLOPE_DEG)
FAR_FOOT_X = -FOOT_X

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
    extra=ramp_extra(SLOPE_DEG),
)


def with_slope(slope_deg: float) -> ScenarioSpec:
    """Ramp15 with a ramp of ``slope_deg`` degrees (checked by ``slamgym.envs.conditions``)."""
    return dataclasses.replace(SPEC, extra=ramp_extra(float(slope_deg)))
