"""The action check SlamEnv and NavigateEnv share: two finite real numbers, or a clear error."""

from __future__ import annotations

import math

import numpy as np

FLOAT_TYPES = (np.dtype(np.float32), np.dtype(np.float64))
REAL_KINDS = "biuf"  # bool, signed and unsigned integers, floats: what a float Box accepts


class ActionError(ValueError):
    """An action that is not two finite real numbers (wrong shape, dtype, NaN or inf)."""


def action_pair(action, expected: str) -> tuple[float, float]:
    """``action`` as two Python floats; :class:`ActionError` naming it and ``expected`` when it
    is not a (2,) array-like of finite real numbers. Strings, complex numbers, objects and
    ragged or nested sequences are refused rather than converted (a string "1" or a complex
    number's real part would be a silent guess)."""
    if type(action) is np.ndarray and action.shape == (2,) and action.dtype in FLOAT_TYPES:
        a0, a1 = action.tolist()  # the policy's float32 or float64 pair: exact floats
    else:
        try:
            a = np.asarray(action)
        except (TypeError, ValueError, OverflowError) as exc:  # ragged, or an odd object
            raise ActionError(f"action {action!r} ({exc}); expected {expected}") from None
        if a.dtype.kind not in REAL_KINDS:
            raise ActionError(f"action {action!r} has dtype {a.dtype}; expected {expected}")
        if a.shape != (2,):
            raise ActionError(f"action shape {a.shape}; expected {expected}")
        a0, a1 = float(a[0]), float(a[1])
    if not (math.isfinite(a0) and math.isfinite(a1)):
        raise ActionError(f"action {[a0, a1]} is not finite; expected {expected}")
    return a0, a1
