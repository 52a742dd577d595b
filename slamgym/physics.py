"""Physics-error checks: a diverged simulation is an error, never a silent reset.

The scenes set ``<flag autoreset="disable"/>`` so MuJoCo keeps a bad state instead of resetting
it; :func:`check_physics` then turns MuJoCo's warning counters and non-finite state into a
:class:`PhysicsError` (dm_control's convention).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

# Warnings that mean the state can no longer be trusted. mjWARN_CONTACTFULL / CNSTRFULL mean
# contacts were dropped, which also invalidates the physics.
FATAL_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_CONTACTFULL,
    mujoco.mjtWarning.mjWARN_CNSTRFULL,
    mujoco.mjtWarning.mjWARN_BADCTRL,
)


class PhysicsError(RuntimeError):
    """The MuJoCo simulation diverged or lost constraints; the episode cannot go on."""


_FATAL_INDEX = np.array([int(w) for w in FATAL_WARNINGS])


def warning_counts(data: mujoco.MjData) -> np.ndarray:
    """How often each of :data:`FATAL_WARNINGS` fired so far (one vectorised read: this runs
    every env step)."""
    return data.warning.number[_FATAL_INDEX]


def check_physics(data: mujoco.MjData, baseline: np.ndarray) -> None:
    """Raise PhysicsError if a fatal warning fired since ``baseline`` or the state is not finite."""
    counts = warning_counts(data)
    if (counts > baseline).any():
        fired = np.flatnonzero(counts > baseline)
        names = ", ".join(FATAL_WARNINGS[i].name for i in fired)
        raise PhysicsError(
            f"MuJoCo warning {names} at t={data.time:.3f} s "
            f"(info {[data.warning[int(FATAL_WARNINGS[i])].lastinfo for i in fired]}); "
            "the state diverged. Lower the timestep or check the commanded speeds."
        )
    # a sum is finite only if every term is (or it overflows, past 1e308: diverged too)
    if not math.isfinite(data.qpos.sum() + data.qvel.sum()):
        raise PhysicsError(f"non-finite state at t={data.time:.3f} s; the simulation diverged.")
