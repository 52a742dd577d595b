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
