import os

import pytest

# Offscreen rendering without a display: EGL (or OSMesa) must be chosen before MuJoCo's GL loads.
os.environ.setdefault("MUJOCO_GL", "egl")

import slamgym  # noqa: E402,F401  (registers the envs)
from slamgym.envs.scenarios import SCENARIOS  # noqa: E402

SCENARIO_NAMES = list(SCENARIOS)


@pytest.fixture(params=SCENARIO_NAMES)
def scenario(request):
    return request.param
