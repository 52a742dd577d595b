import json

import pytest

from slamgym.evaluation.bench import RECORD_FIELDS, BenchConfig, format_tables, run_bench
from slamgym.evaluation.trajectory import read_tum


def test_bench_writes_every_output(tmp_path):
    config = BenchConfig(
        scenarios=("Static",), frontends=("wheel",), laps=0.1, seed=0, workers=1, out=str(tmp_path)
    )
    results = run_bench(config)

    def no_nan(token):
        raise AssertionError(f"results.json holds {token}, which is not JSON")

    records = json.loads((tmp_path / "results.json").read_text(), parse_constant=no_nan)
    assert {r["delta_m"] for r in records} == {10.0, 1.0}
    assert all(set(RECORD_FIELDS) == set(r) for r in records)
    gt = read_tum(tmp_path / "Static" / "ground_truth.tum")
    est = read_tum(tmp_path / "Static" / "wheel.tum")
    assert len(gt.stamps) == len(est.stamps) == len(results[0]["ground_truth"][0])
    assert (tmp_path / "results.csv").read_text().startswith(",".join(RECORD_FIELDS))
    assert "Table 4.1" in (tmp_path / "results.md").read_text()
    resolved = json.loads((tmp_path / "config.json").read_text())
    assert resolved["frontends"]["Static"]["wheel"]  # the front-end's configuration is kept
    for png in (tmp_path / "Static" / "trajectories.png", tmp_path / "error_vs_distance.png"):
        assert png.stat().st_size > 10_000
    text = format_tables(records)
    assert "Static" in text and "wheel" in text
    ate = next(r["ate_m"] for r in records if r["delta_m"] == 10.0)
    assert ate == pytest.approx(results[0]["records"][0]["ate_m"])


def test_results_md_names_the_command_that_wrote_it():
    from slamgym.evaluation.bench import bench_command, markdown_tables

    config = BenchConfig(
        scenarios=("Static", "Ramp30"), frontends=("wheel",), laps=0.5, seeds=(0, 1),
        profile="ideal",
    )  # fmt: skip
    command = bench_command(config)
    assert command == (
        "slamgym bench --scenarios Static,Ramp30 --frontends wheel --laps 0.5 --seeds 0,1 "
        "--profile ideal"
    )
    head = markdown_tables([], config).splitlines()
    assert head[0] == "# slamgym bench: 0.5 laps, seed 0, 1, ideal profile"
    assert head[2] == f"Written by `{command}`."
    from slamgym.cli import build_parser

    args = build_parser().parse_args(command.split()[1:])  # it parses as it reads
    assert (args.laps, args.seeds, args.profile) == (0.5, [0, 1], "ideal")


def test_variation_none_benches_the_fixed_run(tmp_path):
    """--variation none: every seed starts on the route's start and drives the nominal driver;
    the default varies both."""
    from slamgym.evaluation.bench import bench_command

    draws = {}
    for variation in ("none", "seeded"):
        config = BenchConfig(
            scenarios=("Static",), frontends=("wheel",), laps=0.02, seeds=(0, 1), workers=1,
            out=str(tmp_path / variation), variation=variation,
        )  # fmt: skip
        run_bench(config)
        runs = json.loads((tmp_path / variation / "config.json").read_text())["runs"]
        draws[variation] = [run["draws"] for run in runs.values()]
    assert all(d["start_offset"] == [0.0, 0.0, 0.0] for d in draws["none"])
    assert draws["none"][0]["drive"] == draws["none"][1]["drive"]
    seeded = draws["seeded"]
    assert seeded[0]["start_offset"] != seeded[1]["start_offset"]
    assert seeded[0]["drive"] != draws["none"][0]["drive"]
    assert bench_command(config).endswith("--profile realistic")  # the default is not spelled
    assert bench_command(BenchConfig(("Static",), ("wheel",), variation="none")).endswith(
        "--variation none"
    )


def test_tables_show_a_failed_frontend_as_failed_not_as_missing():
    from slamgym.evaluation.bench import markdown_tables

    nan = float("nan")
    base = {k: None for k in RECORD_FIELDS} | {"scenario": "Static", "seed": 0}
    records = [
        base | {"frontend": "crashes", "delta_m": d, "ate_m": nan, "rte_pct": nan,
                "rre_deg_per_m": nan, "seconds_per_scan": 0.01,
                "error": "front-end failed at t = 129.00 s: RuntimeError: indeterminate"}
        for d in (10.0, 1.0)
    ] + [
        base | {"frontend": "short", "delta_m": d, "ate_m": nan, "rte_pct": nan,
                "rre_deg_per_m": nan, "seconds_per_scan": 0.01,
                "error": "ValueError: the path is shorter than delta"}
        for d in (10.0, 1.0)
    ]  # fmt: skip
    text = markdown_tables(records, BenchConfig(scenarios=("Static",), frontends=("crashes",)))

    def rows(name):
        return [line for line in text.splitlines() if line.startswith(f"| {name} ")]

    assert [("failed" in r, "–" in r) for r in rows("crashes")[:2]] == [(True, False)] * 2
    assert [("failed" in r, "–" in r) for r in rows("short")[:2]] == [(False, True)] * 2
    assert "10.0" in rows("crashes")[2]  # ms per scan: its time until it failed
