"""slamgym: the synthetic 3D-SLAM benchmark of an iiLab-like hall as MuJoCo + Gymnasium envs.

``import slamgym`` registers the six scenario envs (``slamgym/Static-v0`` ...).
"""

import os
from importlib.metadata import PackageNotFoundError, version

# MuJoCo picks its OpenGL back-end when it is first imported; without a display, GLFW cannot
# work, so default to EGL (headless) unless the user chose one (MUJOCO_GL=osmesa also works).
if not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")

try:
    __version__ = version("slamgym")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0+unknown"

from slamgym.envs.registration import register_envs

register_envs()

__all__ = ["__version__", "register_envs"]
