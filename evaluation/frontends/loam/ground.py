"""Ground extraction, LeGO-LOAM's way: on the lower rings, two vertically adjacent returns of
the same column whose connecting segment is within ``max_angle_deg`` of horizontal (in the
scan frame, i.e. base_link's x-y plane) are both floor.

Only the rings that look down can see the floor near the robot: the VLP-16's lower 8 rings
(-15 ... -1 deg) give 7 ring pairs, LeGO-LOAM's ``groundScanInd = 7``. The floor the robot
stands on is level in this frame even on a ramp; a slope ahead at more than ``max_angle_deg``
is not ground (it is segmented like any other obstacle).
"""

from __future__ import annotations

import numpy as np

from slamgym.evaluation.frontends.loam.projection import RangeImage


class GroundError(ValueError):
    """Bad ground-extraction parameters."""


def extract_ground(image: RangeImage, ring_pairs: int = 7, max_angle_deg: float = 10.0):
    """(R, C) bool: True for floor points.

    ``ring_pairs``: pairs (r, r + 1) examined, from the lowest ring up; ``max_angle_deg``: the
    largest slope of the segment between the pair's two returns counted as floor.
    """
    n_rings = image.shape[0]
    if not 1 <= ring_pairs <= n_rings - 1:
        raise GroundError(f"ring_pairs must be in 1..{n_rings - 1}, got {ring_pairs!r}")
    if not 0 < max_angle_deg < 90:
        raise GroundError(f"max_angle_deg must be in (0, 90), got {max_angle_deg!r}")
    lo, hi = image.xyz[:ring_pairs], image.xyz[1 : ring_pairs + 1]
    both = image.valid[:ring_pairs] & image.valid[1 : ring_pairs + 1]
    d = hi - lo
    slope = np.abs(np.arctan2(d[..., 2], np.hypot(d[..., 0], d[..., 1])))
    pair = both & (slope <= np.deg2rad(max_angle_deg))
    ground = np.zeros(image.shape, dtype=bool)
    ground[:ring_pairs] |= pair
    ground[1 : ring_pairs + 1] |= pair
    return ground
