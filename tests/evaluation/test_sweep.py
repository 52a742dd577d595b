"""``slamgym bench --sweep``: the scenario x value x seed grid writes its table, records and
plots with one row per value; bad sweeps are refused naming what is wrong."""

from __future__ import annotations

import json

import numpy as np
import pytest

from slamgym.cli import main
from slamgym.evaluation import bench_runs
from slamgym.evaluation.bench import BenchConfig, bench_command, run_bench
from slamgym.evaluation.sweep import SweepError, check_sweep, parse_sweep


def test_sweep_grid_writes_table_records_and_plots(tmp_path):
    config = BenchConfig(
        scenarios=("Dynamic",), frontends=("wheel",), laps=0.006, seeds=(0, 1), workers=1,
        out=str(tmp_path), sweep="pedestrians", sweep_values=(0, 5),
    )  # fmt: skip
    results = run_bench(config, progress=False)
    assert [(r["conditions"]["pedestrians"], r["seed"]) for r in results] == [
        (0, 0), (0, 1), (5, 0), (5, 1)
    ]  # fmt: skip
    # each run drove the scene it asked for: its walkers' draws, one per person
    runs = json.loads((tmp_path / "config.json").read_text())["runs"]
    assert sorted(runs) == [f"Dynamic/pedestrians={v}/seed_{s}" for v in (0, 5) for s in (0, 1)]
    for key, run in runs.items():
        assert len(run["draws"]["walker_speed"]) == int(key.split("=")[1].split("/")[0])
    for v in (0, 5):
        for s in (0, 1):
            assert bench_runs.run_path(tmp_path, "Dynamic", s, {"pedestrians": v}).is_file()
            assert (tmp_path / "Dynamic" / f"pedestrians={v}" / f"seed_{s}" / "wheel.tum").is_file()

    records = json.loads((tmp_path / "results.json").read_text())
    per_run = [r for r in records if "kind" not in r]
    assert len(per_run) == 2 * 2 * 2  # values x seeds x Δ
    assert all(r["sweep"] == "pedestrians" for r in per_run)
    sweep = [r for r in records if r.get("kind") == "sweep"]
    assert sorted((r["sweep_value"], r["delta_m"]) for r in sweep) == [
        (0, 1.0), (0, 10.0), (5, 1.0), (5, 10.0)
    ]  # fmt: skip
    for rec in sweep:  # the mean and spread over the two seeds, by hand
        rte = [
            r["rte_pct"]
            for r in per_run
            if r["sweep_value"] == rec["sweep_value"] and r["delta_m"] == rec["delta_m"]
        ]
        if all(v is not None for v in rte):
            assert rec["rte_pct"]["n"] == 2
            assert rec["rte_pct"]["mean"] == pytest.approx(np.mean(rte))
            assert rec["rte_pct"]["std"] == pytest.approx(np.std(rte, ddof=1))
    assert any(r["rte_pct"]["n"] == 2 for r in sweep)  # Δ = 1 m has values at 0.006 laps
    truth = [r for r in records if r.get("kind") == "sweep_ground_truth"]
    assert [r["sweep_value"] for r in truth] == [0, 5]
    gt_z = [res["ground_truth"][1][:, 2, 3] for res in results[:2]]
    assert truth[0]["max_rise_m"]["mean"] == pytest.approx(np.mean([z.max() - z[0] for z in gt_z]))
    assert truth[0]["distance_m"]["mean"] > 1.0

    md = (tmp_path / "results.md").read_text()
    assert "## Sweep of pedestrians" in md and "### Dynamic: errors against pedestrians" in md
    rows = [line for line in md.splitlines() if line.startswith(("| 0 ", "| 5 "))]
    assert len(rows) == 4  # a row per value in the errors table and in the ground-truth table
    assert "Dynamic pedestrians=5 s1" in md  # the per-run tables' columns
    assert bench_command(config).endswith("--sweep pedestrians=0,5")
    csv = (tmp_path / "results.csv").read_text().splitlines()
    assert csv[0].endswith(",sweep,sweep_value") and len(csv) == 1 + len(per_run)
    for name in ("ate", "rte", "rre", "ground_truth"):
        assert (tmp_path / f"sweep_{name}.png").stat().st_size > 10_000

    # resumable: every run is found again, keyed by its value
    assert len(bench_runs.finished_runs(tmp_path, config, config.grid())) == 4


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("slope=1,2", r"unknown scenario condition 'slope'; known: pedestrians"),
        ("ramp_angle=10,50", r"ramp_angle = 50.0 deg is out of range; expected \[5, 40\]"),
        ("ramp_angle=10,ten", r"'ten' is not a number"),
        ("pedestrians=1,2.5", r"'2.5' is not an integer"),
        ("ramp_angle", r"expected NAME=V1,V2"),
        ("ramp_angle=10,10", r"given twice"),
    ],
)
def test_bad_sweeps_are_refused(text, match):
    with pytest.raises(ValueError, match=match):
        parse_sweep(text)


def test_sweep_must_apply_to_every_scenario(capsys):
    assert parse_sweep("zone_friction=0.1,0.8") == ("zone_friction", (0.1, 0.8))
    check_sweep(["Ramp15", "ramp30"], "ramp_angle")
    with pytest.raises(SweepError, match=r"does not apply to Static.*--scenarios Ramp15,Ramp30"):
        check_sweep(["Ramp30", "Static"], "ramp_angle")
    argv = ["bench", "--scenarios", "Static", "--sweep", "ramp_angle=10,20", "--frontends", "wheel"]
    assert main([*argv, "--out", "unused"]) == 2
    assert "ramp_angle (the ramp's slope) does not apply to Static" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_info:
        main(["bench", "--scenarios", "Ramp30", "--sweep", "ramp_angle=45"])
    assert exit_info.value.code == 2
    assert "ramp_angle = 45.0 deg is out of range" in capsys.readouterr().err
