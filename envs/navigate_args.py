"""NavigateEnv's constructor arguments, checked before anything is built (errors name the value
and what was expected)."""

from __future__ import annotations

import math

from slamgym import constants as C


def check_arguments(
    goal_distance,
    goal_tolerance,
    scan_range,
    max_steps,
    max_linear_speed,
    max_angular_speed,
    pose_source,
    render_mode,
    scan_noise_std,
) -> tuple[float, float]:
    """Raise ``ValueError`` for a bad argument; return ``goal_distance`` as (min, max) m."""
    lo, hi = _pair(goal_distance, "goal_distance")
    _positive(goal_tolerance, "goal_tolerance")
    _positive(scan_range, "scan_range")
    if not (isinstance(max_steps, int) and max_steps >= 1):
        raise ValueError(f"max_steps = {max_steps!r}; expected an integer >= 1")
    if not 0 < max_linear_speed <= C.MAX_LINEAR_SPEED:
        raise ValueError(
            f"max_linear_speed = {max_linear_speed!r}; expected (0, {C.MAX_LINEAR_SPEED}] m/s"
        )
    if not 0 < max_angular_speed <= C.MAX_ANGULAR_SPEED:
        raise ValueError(
            f"max_angular_speed = {max_angular_speed!r}; expected (0, {C.MAX_ANGULAR_SPEED}] rad/s"
        )
    if pose_source not in ("ground_truth", "slam"):
        raise ValueError(f"pose_source = {pose_source!r}; expected 'ground_truth' or 'slam'")
    if render_mode not in (None, "rgb_array"):
        raise ValueError(f"render_mode = {render_mode!r}; expected None or 'rgb_array'")
    if scan_noise_std is not None and not (
        isinstance(scan_noise_std, int | float) and scan_noise_std >= 0
    ):
        raise ValueError(f"scan_noise_std = {scan_noise_std!r}; expected a number >= 0 (m)")
    return lo, hi


def _pair(value, name: str) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}; expected (min m, max m)") from None
    if not (0 < lo <= hi and math.isfinite(hi)):
        raise ValueError(f"{name} = {value!r}; expected 0 < min <= max (m)")
    return lo, hi


def _positive(value, name: str) -> None:
    if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
        raise ValueError(f"{name} = {value!r}; expected a positive number")
