"""The bench grid on Ray returns exactly what the local runner returns (timings aside), a
front-end of a user's own (examples/my_frontend.py, by name) included."""

import json
import sys
from pathlib import Path

import numpy as np
import pytest
import ray  # the optional extra "ray"; the dev extra (and so CI) installs it

from slamgym.evaluation.bench import BenchConfig, run_bench
from slamgym.evaluation.ray_runner import run_on_ray
from slamgym.evaluation.trajectory import read_tum

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = "examples.my_frontend:make"
GRID = {"scenarios": ("Static", "SymmetricCorridor"), "frontends": ("wheel", EXAMPLE), "laps": 0.01}
SEEDS = (0, 1)


@pytest.fixture(scope="module")
def local_ray():
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(ROOT)  # Ray puts the driver's working directory on its workers' sys.path
        mp.setattr(sys, "path", [str(ROOT), *sys.path])  # and the local runner imports here
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
        yield
        ray.shutdown()


def _records(out):
    records = json.loads((out / "results.json").read_text())
    for r in records:
        if "kind" not in r:  # a per-seed record (the statistics follow them)
            r.pop("seconds_per_scan")  # wall-clock timing, the only field allowed to differ
    return records


def test_ray_grid_equals_local_runner(tmp_path, local_ray):
    local = tmp_path / "local"
    on_ray = tmp_path / "ray"
    run_bench(BenchConfig(**GRID, seeds=SEEDS, workers=1, out=str(local)))
    run_bench(BenchConfig(**GRID, seeds=SEEDS, ray="local", out=str(on_ray)))
    a, b = _records(local), _records(on_ray)
    runs = [r for r in a if "kind" not in r]  # the per-seed records, not the statistics
    assert len(runs) == 2 * 2 * 2 * 2  # scenarios x seeds x front-ends x deltas
    assert {(r["scenario"], r["seed"]) for r in runs} == {
        (s, seed) for s in GRID["scenarios"] for seed in SEEDS
    }
    assert a == b
    for scenario in GRID["scenarios"]:
        for seed in SEEDS:
            for name in ("ground_truth", "wheel", "examples.my_frontend_make"):
                ta = read_tum(local / scenario / f"seed_{seed}" / f"{name}.tum")
                tb = read_tum(on_ray / scenario / f"seed_{seed}" / f"{name}.tum")
                np.testing.assert_array_equal(ta.stamps, tb.stamps)
                np.testing.assert_array_equal(ta.poses, tb.poses)


def test_task_errors_are_reported(local_ray):
    def fails(x):
        raise ValueError(f"bad job {x}")

    from slamgym.evaluation.ray_runner import RayRunnerError

    with pytest.raises(RayRunnerError, match="bad job 3"):
        run_on_ray(fails, [(3,)])

    def power(a, b):
        return a**b

    assert run_on_ray(power, [(2, 3), (3, 2)]) == [8, 9]  # in the jobs' order
