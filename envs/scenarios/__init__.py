"""The six scenarios of the seed's Table 3.2, as data (``ScenarioSpec``), in the table's order.

``SCENARIOS`` maps the command-line name (the env id stem) to the spec;
:func:`get_scenario` looks one up by name or env id, ignoring case.
"""

from __future__ import annotations

from .base import PedestrianLoop, ScenarioSpec
from .corridor import SPEC as SYMMETRIC_CORRIDOR
from .dynamic import SPEC as DYNAMIC
from .ramp15 import SPEC as RAMP15
from .ramp30 import SPEC as RAMP30
from .slippery import SPEC as SLIPPERY_ZONE
from .static import SPEC as STATIC

SCENARIOS: dict[str, ScenarioSpec] = {
    spec.name: spec for spec in (STATIC, DYNAMIC, RAMP15, RAMP30, SYMMETRIC_CORRIDOR, SLIPPERY_ZONE)
}


def get_scenario(name: str) -> ScenarioSpec:
    """The spec called ``name`` ("Static", "static", "slamgym/Static-v0", ...).

    Raises ValueError naming the bad value and listing the valid names.
    """
    if not isinstance(name, str):
        raise ValueError(f"scenario name must be a string, got {name!r}; valid: {_valid()}")
    key = name.strip()
    if key.lower().startswith("slamgym/"):
        key = key[len("slamgym/") :]
    if key.lower().endswith("-v0"):
        key = key[: -len("-v0")]
    for spec_name, spec in SCENARIOS.items():
        if spec_name.lower() == key.lower():
            return spec
    raise ValueError(f"unknown scenario {name!r}; valid names: {_valid()}")


def _valid() -> str:
    return ", ".join(SCENARIOS)


__all__ = ["SCENARIOS", "PedestrianLoop", "ScenarioSpec", "get_scenario"]
