"""Scenario conditions: the quantities a robustness sweep varies, as env keyword arguments.

Each condition belongs to the scenarios that have the thing it sets, and takes values in a
range (the unit is the keyword's):

===================  ==================  ==========  ==================  ===================
keyword              what                range       unit                scenarios (default)
===================  ==================  ==========  ==================  ===================
``pedestrians``      walkers in the hall  0 … 8       people (integer)    Dynamic (3)
``pedestrian_speed`` every walker's pace  0.1 … 2.5   m/s                 Dynamic (0.8)
``zone_friction``    the slippery zone's  0.01 … 1.5  (coefficient)       SlipperyZone (0.08)
                     sliding friction
``ramp_angle``       the ramp's slopes    5 … 40      deg                 Ramp15 (15),
                                                                          Ramp30 (30)
``corridor_length``  the mirrored walls'  5 … 30      m                   SymmetricCorridor
                     length                                               (25)
===================  ==================  ==========  ==================  ===================

``None`` (every keyword's default) and a scenario's own value leave the scenario exactly as it
is (the scene file and the spec, bit for bit); another value rebuilds what it sets: the spec
(:func:`conditioned_spec`: the route, the people, the facts in ``extra``) and the scene
(:mod:`slamgym.envs.scene_edits`). A value of the wrong type, outside its range or for a
scenario without that thing raises ``ValueError`` naming it and what was expected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from slamgym.envs.scenarios import (
    ScenarioSpec,
    corridor,
    dynamic,
    get_scenario,
    ramp15,
    ramp30,
    slippery,
)
from slamgym.envs.scenarios.ramp_geometry import ANGLE_RANGE_DEG


@dataclass(frozen=True)
class Condition:
    """One condition: its keyword, unit, closed range, the scenarios it applies to."""

    name: str
    what: str
    unit: str
    low: float
    high: float
    scenarios: tuple[str, ...]
    integer: bool = False

    def check(self, value) -> int | float:
        """``value`` as this condition's type; ``ValueError`` when it is not one in range."""
        kind = "an integer" if self.integer else "a number"
        ok_type = isinstance(value, int) if self.integer else isinstance(value, int | float)
        if isinstance(value, bool) or not ok_type or not math.isfinite(value):
            raise ValueError(
                f"{self.name} = {value!r}; expected {kind} in [{self.low:g}, {self.high:g}] "
                f"{self.unit} ({self.what})"
            )
        if not self.low <= value <= self.high:
            raise ValueError(
                f"{self.name} = {value!r} {self.unit} is out of range; expected "
                f"[{self.low:g}, {self.high:g}] {self.unit} ({self.what})"
            )
        return int(value) if self.integer else float(value)


CONDITIONS: dict[str, Condition] = {
    c.name: c
    for c in (
        Condition(
            "pedestrians",
            "the number of people walking",
            "people",
            0,
            dynamic.MAX_PEDESTRIANS,
            ("Dynamic",),
            integer=True,
        ),
        Condition("pedestrian_speed", "every walker's speed", "m/s", 0.1, 2.5, ("Dynamic",)),
        Condition(
            "zone_friction",
            "the slippery zone's sliding friction coefficient",
            "",
            *slippery.FRICTION_RANGE,
            ("SlipperyZone",),
        ),
        Condition("ramp_angle", "the ramp's slope", "deg", *ANGLE_RANGE_DEG, ("Ramp15", "Ramp30")),
        Condition(
            "corridor_length",
            "the corridor walls' length",
            "m",
            *corridor.LENGTH_RANGE_M,
            ("SymmetricCorridor",),
        ),
    )  # fmt: skip
}


def get_condition(name: str) -> Condition:
    """The condition called ``name``; ``ValueError`` listing the known ones."""
    if name not in CONDITIONS:
        raise ValueError(f"unknown scenario condition {name!r}; known: {', '.join(CONDITIONS)}")
    return CONDITIONS[name]


def scenario_value(scenario: str, name: str) -> int | float:
    """The value of condition ``name`` in ``scenario`` as registered (e.g. Ramp30: 30 deg)."""
    spec = get_scenario(scenario)
    if name == "pedestrians":
        return len(spec.pedestrians)
    if name == "pedestrian_speed":
        return spec.pedestrians[0].speed
    if name == "zone_friction":
        return spec.extra["zone_friction"]
    if name == "ramp_angle":
        return spec.extra["ramp_slope_deg"]
    if name == "corridor_length":
        lo, hi = spec.extra["corridor_x_range"]
        return hi - lo
    raise ValueError(f"unknown scenario condition {name!r}; known: {', '.join(CONDITIONS)}")


def check_conditions(scenario: str, values: dict) -> dict:
    """The conditions of ``values`` (keyword -> value) that change ``scenario``, checked:
    ``None`` and the scenario's own values are dropped. ``ValueError`` for an unknown keyword,
    a bad value, or a condition ``scenario`` does not have."""
    name = get_scenario(scenario).name
    out = {}
    for key, value in values.items():
        if value is None:
            continue
        cond = get_condition(key)
        if name not in cond.scenarios:
            raise ValueError(
                f"{key} = {value!r} does not apply to scenario {name}: {cond.what} is a "
                f"condition of {', '.join(cond.scenarios)} only"
            )
        checked = cond.check(value)
        if checked != scenario_value(name, key):
            out[key] = checked
    return out


def conditioned_spec(spec: ScenarioSpec, conditions: dict) -> ScenarioSpec:
    """``spec`` under the checked ``conditions`` (:func:`check_conditions`); ``spec`` itself
    when there are none."""
    if not conditions:
        return spec
    if spec.name == "Dynamic":
        return dynamic.with_people(
            conditions.get("pedestrians"), conditions.get("pedestrian_speed")
        )
    if spec.name == "SlipperyZone":
        return slippery.with_friction(conditions["zone_friction"])
    if spec.name == "Ramp15":
        return ramp15.with_slope(conditions["ramp_angle"])
    if spec.name == "Ramp30":
        return ramp30.with_slope(conditions["ramp_angle"])
    if spec.name == "SymmetricCorridor":
        return corridor.with_length(conditions["corridor_length"])
    raise ValueError(f"scenario {spec.name} has no conditions; got {conditions!r}")


def edits_scene(conditions: dict) -> bool:
    """Whether the checked ``conditions`` change the scene (a walker's speed does not)."""
    return any(key != "pedestrian_speed" for key in conditions)
