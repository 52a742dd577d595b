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


def _read_rrd(path) -> dict[str, list[dict]]:
    """A Rerun recording read back with the SDK: entity path -> its rows (static ones first,
    then by sim time), each ``{column: value}`` with arrays as numpy."""
    import numpy as np
    from rerun.chunk import RrdReader

    rows: dict[str, list[dict]] = {}
    for chunk in RrdReader(path).store().stream():
        batch = chunk.to_record_batch()
        for i in range(batch.num_rows):
            row = {}
            for name in batch.schema.names:
                value = batch.column(name)[i]
                if name == "sim_time":
                    row[name] = value.value / 1e9  # a duration in ns
                elif ":" in name:  # a component: a list of values
                    row[name] = np.asarray(value.as_py())
            rows.setdefault(chunk.entity_path, []).append(row)
    for entity in rows.values():
        entity.sort(key=lambda r: r.get("sim_time", -1.0))
    return rows


@pytest.fixture
def read_rrd():
    return _read_rrd
