"""Physics-error checks: a diverged simulation is an error, never a silent reset.

The scenes set ``<flag autoreset="disable"/>`` so MuJoCo keeps a bad state instead of resetting
it; :func:`check_physics` then turns MuJoCo's warning counters and non-finite state into a
:class:`PhysicsError` (dm_control's convention).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from numba import njit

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
    if not _healthy(data.warning.number, _FATAL_INDEX, baseline, data.qpos, data.qvel):
        raise _divergence(data, baseline)


class PhysicsCheck:
    """:func:`check_physics` for one ``MjData``, against the warning counts at :meth:`rebase`.

    Its arrays are looked up once, and the test is one compiled call: SlamEnv checks after
    every 5 ms substep, NavigateEnv after every step.
    """

    def __init__(self, data: mujoco.MjData) -> None:
        self.data = data
        self._number, self._qpos, self._qvel = data.warning.number, data.qpos, data.qvel
        self.baseline = warning_counts(data)

    def rebase(self) -> None:
        """Count warnings from now on (after a reset)."""
        self.baseline = warning_counts(self.data)

    def __call__(self) -> None:
        if not _healthy(self._number, _FATAL_INDEX, self.baseline, self._qpos, self._qvel):
            raise _divergence(self.data, self.baseline)


@njit(cache=True, nogil=True)
def _healthy(number, fatal, baseline, qpos, qvel) -> bool:
    """No fatal warning counted past ``baseline`` and every qpos, qvel entry finite."""
    for k in range(fatal.shape[0]):
        if number[fatal[k]] > baseline[k]:
            return False
    for x in qpos:
        if not math.isfinite(x):
            return False
    for x in qvel:
        if not math.isfinite(x):
            return False
    return True


def _divergence(data: mujoco.MjData, baseline: np.ndarray) -> PhysicsError:
    """The error :func:`check_physics` raises, naming the warnings that fired."""
    counts = warning_counts(data)
    fired = np.flatnonzero(counts > baseline)
    if not len(fired):
        return PhysicsError(f"non-finite state at t={data.time:.3f} s; the simulation diverged.")
    names = ", ".join(FATAL_WARNINGS[i].name for i in fired)
    return PhysicsError(
        f"MuJoCo warning {names} at t={data.time:.3f} s "
        f"(info {[data.warning[int(FATAL_WARNINGS[i])].lastinfo for i in fired]}); "
        "the state diverged. Lower the timestep or check the commanded speeds."
    )
