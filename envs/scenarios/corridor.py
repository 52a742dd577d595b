"""SymmetricCorridor: two mirrored walls in the central corridor (seed Table 3.2, Fig. 3.7a).

"Two symmetric walls were introduced into a central corridor to create a visually ambiguous
environment. The geometry and textures of both walls were intentionally mirrored". The walls
(``assets/add_corridor.xml``) run along the central aisle from x = -12.5 to 12.5, 2.8 m high,
inner faces at y = +-1.7 (a 3.4 m wide corridor, centre line y = 0), with identical buttresses
on their outer faces.

The lap (121.4 m; Table 3.2: 237 m in two laps) drives through the corridor in both directions:
east on the lane y = -0.6, a U-turn loop in the open east end of the central aisle, west on
y = +0.6, a U-turn loop at the west end (the lanes keep 1.1 m from the walls).

:func:`with_length` is the scenario with walls of another length (``corridor_length``, 5 to
30 m, centred on x = 0; :func:`buttresses` places the five buttresses per side); the lap stays
as it is, so a shorter corridor leaves more of the straight open.
"""

from __future__ import annotations

import dataclasses

from .base import ScenarioSpec

CENTER_Y = 0.0
X_RANGE = (-12.5, 12.5)
INNER_HALF_WIDTH = 1.7  # inner faces at CENTER_Y +- this
WALL_HEIGHT = 2.8
BUTTRESS_HALF_X = 0.15
#: the wall lengths (m) the lap allows: at 30 m the walls end 1.5 m before the U-turns begin
LENGTH_RANGE_M = (5.0, 30.0)

ROUTE = (
    # eastbound through the corridor (lane y = -0.6)
    (-16.5, -0.6),
    (16.5, -0.6),
    # U-turn loop in the east end of the central aisle
    (18.0, -4.8),
    (22.6, -4.8),
    (22.6, 4.8),
    (18.0, 4.8),
    # westbound through the corridor (lane y = +0.6)
    (16.5, 0.6),
    (-16.5, 0.6),
    # U-turn loop in the west end, past the west gate
    (-18.0, 4.8),
    (-22.6, 4.8),
    (-22.6, -4.8),
    (-18.0, -4.8),
)


def _extra(x_range: tuple[float, float]) -> dict:
    return {
        "corridor_center_y": CENTER_Y,
        "corridor_x_range": x_range,
        "corridor_width": 2 * INNER_HALF_WIDTH,
        "corridor_wall_height": WALL_HEIGHT,
        "corridor_geom_prefix": "corridor_",  # twins: corridor_*_n_* <-> corridor_*_s_*
    }


SPEC = ScenarioSpec(
    name="SymmetricCorridor",
    scene="scene_corridor.xml",
    description=(
        "Two walls are added to the central corridor through which the robot navigates, "
        "creating a low-feature, symmetrical environment that challenges SLAM performance "
        "(seed Table 3.2, Fig. 3.7a)."
    ),
    route=ROUTE,
    table_duration_s=316.15,
    table_distance_m=237.0,
    extra=_extra(X_RANGE),
)


def buttresses(length_m: float) -> tuple[float, ...]:
    """x (m) of the five buttresses along each wall: flush with both ends, at the quarters
    and in the middle (as in the scene file for 25 m)."""
    end = 0.5 * length_m - BUTTRESS_HALF_X
    return (-end, -0.25 * length_m, 0.0, 0.25 * length_m, end)


def with_length(length_m: float) -> ScenarioSpec:
    """The corridor with walls ``length_m`` long (checked by ``slamgym.envs.conditions``)."""
    half = 0.5 * float(length_m)
    return dataclasses.replace(SPEC, extra=_extra((-half, half)))
