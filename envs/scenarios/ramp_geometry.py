"""The ramp both ramp scenarios share, as a function of its slope: up-slope, deck, down-slope.

The deck is fixed (0.55 m high, 3 m long from x = -1.5 to 1.5, 2.5 m wide, on the central
aisle's eastbound lane y = -2.5, heading +x); the slope sets how far out the feet lie:
``run = h / tan(theta)``. A slope slab is a box of half-sizes (L/2, width/2, t), L = h /
sin(theta) its slope length and t = 0.3 m its half-thickness, pitched by theta, its centre the
midpoint of its top face moved t along the inward normal: its top face runs exactly from the
floor at the foot to the deck edge (no gap, no step), its ends dip below the floor and into the
deck (t >= h cos(theta) / 2 fills the wedge under the slope for every angle). The scene files
``assets/add_ramp15.xml`` and ``add_ramp30.xml`` hold these numbers for 15 and 30 degrees
(rounded to 1e-6 m); other angles are built from :func:`slabs` (``slamgym.envs.scene_edits``).
"""

from __future__ import annotations

import math

DECK_HEIGHT = 0.55  # m, top of the deck
DECK_LENGTH = 3.0  # m, along the axis, centred on x = DECK_CENTER_X
DECK_CENTER_X = 0.0
AXIS_Y = -2.5  # the ramp's centre line (heading +x)
WIDTH = 2.5
SLAB_HALF_THICKNESS = 0.3
FRICTION = 0.8  # rubber on the ramp's surface
GEOMS = ("ramp_up", "ramp_deck", "ramp_down")
#: the slopes a ramp may have (deg): below 5 deg the feet leave the central aisle's straight
#: (6.3 m of run at 5 deg), above 40 deg the robot's bumper meets the slope before its wheels
ANGLE_RANGE_DEG = (5.0, 40.0)


def foot_x(slope_deg: float) -> float:
    """x (m) of the up-slope's foot, on the axis."""
    return DECK_CENTER_X - DECK_LENGTH / 2 - DECK_HEIGHT / math.tan(math.radians(slope_deg))


def slabs(slope_deg: float) -> dict[str, tuple[tuple[float, float, float], ...]]:
    """``{geom: (pos, size, euler deg)}`` of the three ramp boxes for this slope."""
    theta = math.radians(slope_deg)
    run = DECK_HEIGHT / math.tan(theta)
    half_len = 0.5 * DECK_HEIGHT / math.sin(theta)
    t = SLAB_HALF_THICKNESS
    x_mid = DECK_CENTER_X - DECK_LENGTH / 2 - 0.5 * run  # the up-slope's top-face midpoint
    cx = x_mid + t * math.sin(theta)
    cz = 0.5 * DECK_HEIGHT - t * math.cos(theta)
    size = (half_len, WIDTH / 2, t)
    deck = 0.5 * DECK_HEIGHT
    return {
        "ramp_up": ((cx, AXIS_Y, cz), size, (0.0, -slope_deg, 0.0)),
        "ramp_deck": ((DECK_CENTER_X, AXIS_Y, deck), (DECK_LENGTH / 2, WIDTH / 2, deck), (0, 0, 0)),
        "ramp_down": ((2 * DECK_CENTER_X - cx, AXIS_Y, cz), size, (0.0, slope_deg, 0.0)),
    }


def ramp_extra(slope_deg: float) -> dict:
    """The facts a ramp scenario's spec carries (``ScenarioSpec.extra``) for this slope."""
    foot = foot_x(slope_deg)
    return {
        "ramp_slope_deg": slope_deg,
        "ramp_heading_deg": 0.0,
        "ramp_axis_start": (foot, AXIS_Y),  # the foot of the up-slope, on the centre line
        "foot_x": foot,
        "far_foot_x": 2 * DECK_CENTER_X - foot,
        "deck_x_range": (DECK_CENTER_X - DECK_LENGTH / 2, DECK_CENTER_X + DECK_LENGTH / 2),
        "deck_height": DECK_HEIGHT,
        "ramp_width": WIDTH,
        "ramp_friction": FRICTION,
        "ramp_geoms": GEOMS,
        "drive_over_prefix": "ramp_",  # route clearance ignores the geoms the lap drives over
    }
