import os

import pytest

# Offscreen rendering without a display: EGL (or OSMesa) must be chosen before MuJoCo's GL loads.
os.environ.setdefault("MUJOCO_GL", "egl")

from hypothesis import HealthCheck, settings  # noqa: E402

import slamgym  # noqa: E402,F401  (registers the envs)
from slamgym.envs.scenarios import SCENARIOS  # noqa: E402

SCENARIO_NAMES = list(SCENARIOS)

# The property tests (test_properties_*.py): no per-example deadline, as a loaded 2-core CI
# machine stalls any one example now and then; a modest number of examples each (tests set
# their own max_examples below this). Under CI (the CI variable set) the examples are drawn
# from a fixed seed, so a run is reproducible; locally each run explores new ones.
settings.register_profile(
    "slamgym",
    deadline=None,
    max_examples=60,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=bool(os.environ.get("CI")),
)
settings.load_profile("slamgym")


@pytest.fixture(params=SCENARIO_NAMES)
def scenario(request):
    return request.param
