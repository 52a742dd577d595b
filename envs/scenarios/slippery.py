"""SlipperyZone: a low-friction floor region on the route (seed Table 3.2, Fig. 3.7b).

"A low-traction region was defined by altering the surface friction coefficient of the floor
material within a specific zone. The robot's differential-drive system experienced frequent
slippage when traversing this area". The zone is the thin plate ``slippery_zone`` in
``assets/add_slippery.xml``, 20 m x 15 m over the east half of the central aisle (x 3..23,
y -7.5..7.5). Its friction is written only in that file; this module reads the zone's bounds
and friction from it, so tuning the physics means editing one number there.

The lap (299.6 m; Table 3.2: 589 m in two laps) is the Static layout with central lanes at
y = +-1.5 and all four inner dips deepened to |y| = 3.5. Inside the zone it drives both central
lanes, their U-turn at x = 18, the dips between x = 4 and x = 12 (north and south, with their
corners) and the straight of the east aisle x = 20: about 70 m of straights and turns per lap.

:func:`with_friction` is the scenario with another friction coefficient on the zone
(``zone_friction``, 0.01 to 1.5; the rest of the floor keeps its 0.9).
"""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
from importlib.resources import files
from pathlib import Path

from .base import ScenarioSpec
from .hall_routes import hall_lap

ZONE_FILE = "add_slippery.xml"
ZONE_GEOM = "slippery_zone"
#: the zone frictions the scene accepts: near frictionless up to beyond dry rubber on concrete
FRICTION_RANGE = (0.01, 1.5)


def _asset(name: str) -> Path:
    local = Path(__file__).resolve().parents[2] / "assets" / name  # source tree and wheel alike
    if local.is_file():
        return local
    return Path(str(files("slamgym.assets").joinpath(name)))


def read_zone(path: Path | None = None) -> dict:
    """Bounds (x, y) and friction of the slippery plate, as written in ``add_slippery.xml``."""
    path = _asset(ZONE_FILE) if path is None else path
    for geom in ET.parse(path).getroot().iter("geom"):
        if geom.get("name") == ZONE_GEOM:
            px, py, _ = (float(v) for v in geom.get("pos").split())
            sx, sy, _ = (float(v) for v in geom.get("size").split())
            friction = tuple(float(v) for v in geom.get("friction").split())
            return {
                "zone_min": (px - sx, py - sy),
                "zone_max": (px + sx, py + sy),
                "zone_friction": friction[0],
                "zone_friction_full": friction,
            }
    raise ValueError(f"{path}: no geom named {ZONE_GEOM!r}; the SlipperyZone scene needs it")


ROUTE = hall_lap(out_y=-1.5, back_y=1.5, turn_x=18.0, north_dips=(3.5, 3.5), south_dips=(3.5, 3.5))

SPEC = ScenarioSpec(
    name="SlipperyZone",
    scene="scene_slippery.xml",
    description=(
        "Introduces a low-friction zone that causes wheel slippage, challenging SLAM systems "
        "that depend on wheel odometry (seed Table 3.2, Fig. 3.7b)."
    ),
    route=ROUTE,
    table_duration_s=788.54,
    table_distance_m=589.0,
    extra={"zone_geom": ZONE_GEOM, **read_zone()},
)


def with_friction(friction: float) -> ScenarioSpec:
    """SlipperyZone with the zone's sliding friction ``friction`` (checked by
    ``slamgym.envs.conditions``; the torsional and rolling coefficients stay)."""
    mu = float(friction)
    full = (mu, *SPEC.extra["zone_friction_full"][1:])
    extra = {**SPEC.extra, "zone_friction": mu, "zone_friction_full": full}
    return dataclasses.replace(SPEC, extra=extra)
