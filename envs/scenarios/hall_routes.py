"""The lap shape most scenarios share: out and back along the central aisle, a serpentine
through the north band, down the east aisle, a serpentine through the south band.

Lanes (see ``assets/hall.xml``): north y = 14.3, south y = -14.3, vertical aisles x = -20, -12,
-4, 4, 12, 20; the central aisle is free for |y| <= 5.25. Scenarios differ in the lanes and in
how far each serpentine loop dips toward the centre, which sets the lap length.
"""

from __future__ import annotations

from .base import Point

NORTH_Y = 14.3
SOUTH_Y = -14.3
WEST_X = -20.0
EAST_X = 20.0


def hall_lap(
    out_y: float,
    back_y: float,
    turn_x: float,
    north_dips: tuple[float, float],
    south_dips: tuple[float, float],
    central: tuple[Point, ...] | None = None,
) -> tuple[Point, ...]:
    """One lap as waypoints.

    ``out_y`` / ``back_y``: the central aisle's eastbound and westbound lanes; ``turn_x``: where
    it U-turns; ``north_dips`` / ``south_dips``: the |y| each band's two serpentine loops reach
    (west loop first in the north, east loop first in the south). ``central``: waypoints that
    replace the straight eastbound run (the ramp-30 attempt and its detour).
    """
    n0, n1 = north_dips
    s0, s1 = south_dips
    eastbound = central if central is not None else ((-16.0, out_y),)
    return (
        *eastbound,
        (turn_x, out_y),
        (turn_x, back_y),
        (WEST_X, back_y),
        # north serpentine, west to east
        (WEST_X, NORTH_Y),
        (-12.0, NORTH_Y),
        (-12.0, n0),
        (-4.0, n0),
        (-4.0, NORTH_Y),
        (4.0, NORTH_Y),
        (4.0, n1),
        (12.0, n1),
        (12.0, NORTH_Y),
        (EAST_X, NORTH_Y),
        # the east aisle straight down to the south lane
        (EAST_X, SOUTH_Y),
        # south serpentine, east to west
        (12.0, SOUTH_Y),
        (12.0, -s0),
        (4.0, -s0),
        (4.0, SOUTH_Y),
        (-4.0, SOUTH_Y),
        (-4.0, -s1),
        (-12.0, -s1),
        (-12.0, SOUTH_Y),
        (WEST_X, SOUTH_Y),
        # back up the west aisle into the central aisle
        (WEST_X, out_y),
    )
