"""slamgym-pgo's parameters: :class:`PgoConfig`.

Each field is declared once, with its default and the :class:`Rule` its value must pass
(type, range, unit). ``PgoConfig(...)`` converts and checks every field; :meth:`PgoConfig.dump`
gives the JSON-able dict the front-end stores in config.json, and ``PgoConfig(**dump)``
rebuilds the same config.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field, fields
from typing import Any

import numpy as np

from slamgym.evaluation.frontends.pgo.verification import Checks

WHEEL_MODES = ("off", "degenerate", "always")
ATTITUDE_MODES = ("off", "imu")


class ConfigError(ValueError):
    """A parameter with a value of the wrong type or out of its range."""


def _any(value: Any) -> bool:
    return True


@dataclass(frozen=True)
class Rule:
    """What a parameter's value must be: of ``kind`` (``float`` values are also finite) and
    pass ``test``; ``expected`` completes the error message "<name> = <value>; expected ..."."""

    kind: type
    expected: str
    test: Callable[[Any], bool] = _any

    def parse(self, name: str, value: Any) -> Any:
        """``value`` converted to ``kind``; ConfigError naming ``name`` if it does not fit."""
        converted = self._convert(value)
        if converted is None or not self.test(converted):
            raise ConfigError(f"{name} = {value!r}; expected {self.expected}")
        return converted

    def _convert(self, value: Any) -> Any:
        """``value`` as ``kind``, or None if it is not one (a bool is not a number here)."""
        number = isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))
        if self.kind is float and number and math.isfinite(value):
            return float(value)
        if self.kind is int and number and isinstance(value, numbers.Integral):
            return int(value)
        if self.kind is bool and isinstance(value, (bool, np.bool_)):
            return bool(value)
        if self.kind is str and isinstance(value, str):
            return value
        if self.kind is Checks and isinstance(value, Checks):
            return value
        if self.kind is Checks and isinstance(value, Mapping):  # as dump() writes it
            return Checks(**value)
        return None


def _param(default: Any, rule: Rule) -> Any:
    return field(default=default, metadata={"rule": rule})


def positive(default: float, unit: str) -> Any:
    return _param(default, Rule(float, f"a number > 0 ({unit})", lambda v: v > 0))


def non_negative(default: float, unit: str) -> Any:
    return _param(default, Rule(float, f"a number >= 0 ({unit})", lambda v: v >= 0))


def fraction(default: float) -> Any:
    return _param(default, Rule(float, "a fraction >= 0 and < 1", lambda v: 0 <= v < 1))


def count(default: int) -> Any:
    return _param(default, Rule(int, "an integer >= 1", lambda v: v >= 1))


def flag(default: bool) -> Any:
    return _param(default, Rule(bool, "True or False"))


def choice(default: str, choices: tuple[str, ...]) -> Any:
    return _param(default, Rule(str, f"one of {', '.join(choices)}", lambda v: v in choices))


@dataclass(frozen=True)
class PgoConfig:
    """slamgym-pgo's parameters (the pipeline: :mod:`slamgym.evaluation.frontends.slamgym_pgo`).

    Sigmas of the odometry, wheel and ground factors grow with the keyframe step:
    ``*_sigma_*0`` + ``*_sigma_*_per_m`` x step (m). Loop, wheel, attitude and floor factors are
    Huber-robust. docs/slamgym_pgo.md has the measurements behind the defaults.
    """

    # keyframes: a new one after this much odometry (or wheel) motion since the last
    keyframe_distance: float = positive(1.5, "m")
    keyframe_angle_deg: float = positive(15.0, "deg")
    # a keyframe's submap: its last scans, voxel-downsampled, within a horizontal range
    submap_scans: int = count(5)
    submap_voxel: float = positive(0.2, "m")
    submap_range: float = positive(30.0, "m")
    # loop candidates: keyframes at least min_loop_path of travel back whose graph position is
    # within min(search_radius + drift_rate x travel, max_search_radius)
    min_loop_path: float = positive(20.0, "m")
    search_radius: float = positive(3.0, "m")
    drift_rate: float = non_negative(0.01, "m per m of travel")
    max_search_radius: float = positive(6.0, "m")
    # appearance: the best Scan Context match below max_sc_distance whose yaw is within
    # max_sc_yaw_deg of the graph's prediction
    max_sc_distance: float = positive(0.4, "Scan Context distance")
    max_sc_yaw_deg: float = positive(30.0, "deg")
    # geometry: the ICP pose within the position bound above and a yaw bound of
    # min(max_loop_yaw_deg + yaw_drift_deg_per_m x travel, 3 x max_loop_yaw_deg) of the prediction
    max_loop_yaw_deg: float = positive(5.0, "deg")
    yaw_drift_deg_per_m: float = non_negative(0.02, "deg per m of travel")
    # agreement: a closure that moves its keyframe by more than this is held until a second,
    # within confirm_window keyframes, implies the same correction
    confirm_translation: float = positive(0.15, "m")
    confirm_yaw_deg: float = positive(1.5, "deg")
    confirm_window: int = count(5)
    # odometry factor between consecutive keyframes: translation and rotation sigmas
    odom_sigma_t0: float = positive(0.005, "m")
    odom_sigma_t_per_m: float = non_negative(0.01, "m per m")
    odom_sigma_r0: float = positive(0.001, "rad")
    odom_sigma_r_per_m: float = non_negative(0.002, "rad per m")
    # loop factor sigmas
    loop_sigma_t: float = positive(0.05, "m")
    loop_sigma_r: float = positive(0.005, "rad")
    # wheel factors, the encoders' planar relative pose (x, y, yaw): "always", "off", or
    # "degenerate": only where the submap's weak_direction ratio is below degenerate_ratio (there
    # the odometry factor's information along the weak direction is also reduced) and across a
    # sparse scan
    wheel: str = choice("degenerate", WHEEL_MODES)
    degenerate_ratio: float = positive(0.15, "weak_direction ratio")
    wheel_sigma_t0: float = positive(0.005, "m")
    wheel_sigma_t_per_m: float = non_negative(0.01, "m per m")
    wheel_sigma_yaw: float = positive(0.05, "rad")
    # attitude factors: each keyframe's roll and pitch from the IMU's "up" ("imu") or none
    attitude: str = choice("imu", ATTITUDE_MODES)
    attitude_sigma_deg: float = positive(0.3, "deg")
    # ground motion: the odometry's rise rebuilt scan by scan from its rotation, except while
    # pitching faster than ground_max_pitch_rate_deg; its z sigma in the odometry factor
    ground: bool = flag(True)
    ground_sigma_z0: float = positive(0.002, "m")
    ground_sigma_z_per_m: float = non_negative(0.005, "m per m")
    ground_max_pitch_rate_deg: float = positive(5.0, "deg/s")
    # floor levels: a scan's floor plane within floor_match_deg of level and floor_match_m of a
    # known level's height observes it (height sigma floor_sigma_d, tilt sigma floor_sigma_deg);
    # floor_output: every output moved onto the level its scan's floor plane gives
    floor: bool = flag(True)
    floor_sigma_deg: float = positive(0.2, "deg")
    floor_sigma_d: float = positive(0.01, "m")
    floor_match_deg: float = positive(2.0, "deg")
    floor_match_m: float = positive(0.15, "m")
    floor_output: bool = flag(True)
    # iSAM2 relinearises a keyframe whose update exceeds this (rad / m); far above the factors'
    # sigmas it leaves the incremental solution off the batch optimum (tests/evaluation/pgo)
    relinearize_threshold: float = positive(0.01, "rad / m")
    # a scan with fewer points than this fraction of the recent median is left out of submaps
    min_scan_fraction: float = fraction(0.5)
    # loop closure ICP's acceptance thresholds (a Checks, or the dict dump() writes)
    checks: Checks = field(default_factory=Checks, metadata={"rule": Rule(Checks, "a Checks")})

    def __post_init__(self) -> None:
        for f in fields(self):
            value = f.metadata["rule"].parse(f.name, getattr(self, f.name))
            object.__setattr__(self, f.name, value)

    def dump(self) -> dict[str, Any]:
        """Every field, in declaration order, as plain JSON-able data (``checks`` as a dict)."""
        return asdict(self)
