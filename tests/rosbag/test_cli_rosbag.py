"""`slamgym record` and `slamgym replay` on the command line."""

from __future__ import annotations

import json

import pytest

from slamgym.cli import main


def test_record_refuses_an_existing_output(tmp_path, capsys):
    out = tmp_path / "bag"
    out.mkdir()
    assert main(["record", "Static", str(out), "--laps", "0.01", "--quiet"]) == 1
    assert f"{out} exists; not overwriting" in capsys.readouterr().err
    assert main(["record", "Static,Dynamic", str(tmp_path / "b2"), "--quiet"]) == 2
    assert "one scenario" in capsys.readouterr().err


def test_record_rejects_bad_laps(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["record", "Static", str(tmp_path / "b"), "--laps", "-1"])
    assert "expected a number > 0" in capsys.readouterr().err


def test_replay_prints_bench_tables_and_writes_results(recorded, tmp_path, capsys):
    bag, _, online, _, _ = recorded
    out = tmp_path / "res"
    assert main(["replay", str(bag), "--frontends", "wheel", "--quiet", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "Table 4.1-style (Δ = 10 m)" in text and "Table 4.2-style (Δ = 1 m)" in text
    assert "Ramp30" in text and "wheel" in text
    records = json.loads((out / "results.json").read_text())
    (r10,) = [r for r in records if r["frontend"] == "wheel" and r["delta_m"] == 10.0]
    assert r10["scenario"] == "Ramp30"
    assert abs(r10["ate_m"] - online["wheel"]["ate_m"]) < 1e-9
    assert (out / "Ramp30" / "ground_truth.tum").exists()
    assert (out / "Ramp30" / "wheel.tum").exists()
    # results are never overwritten silently
    assert main(["replay", str(bag), "--frontends", "wheel", "--quiet", "--out", str(out)]) == 1
    assert "exists" in capsys.readouterr().err


def test_replay_of_a_non_bag(tmp_path, capsys):
    assert main(["replay", str(tmp_path), "--frontends", "wheel", "--quiet"]) == 1
    assert "no metadata.yaml" in capsys.readouterr().err


def test_replay_a_ros1_velodyne_bag(layouts, tmp_path, capsys):
    out = tmp_path / "velo"
    args = ["replay", str(layouts["velodyne"]), "--frontends", "wheel,kiss-icp", "--quiet"]
    args += ["--gt-topic", "/mocap/pose", "--odom-topic", "/odom"]
    args += ["--extrinsics", str(layouts["extrinsics"]), "--out", str(out)]
    assert main(args) == 0
    assert "Table 4.1-style" in capsys.readouterr().out
    records = json.loads((out / "results.json").read_text())
    assert {r["frontend"] for r in records} == {"wheel", "kiss-icp"}
    assert all(r["scenario"] == "velodyne" for r in records)


def test_replay_the_seed_layout_skips_the_wheel_frontends(layouts, capsys):
    args = ["replay", str(layouts["seed"]), "--frontends", "wheel,kiss-icp", "--quiet"]
    assert main([*args, "--gt", str(layouts["gt_tum"])]) == 0
    captured = capsys.readouterr()
    assert "skipped wheel: it needs wheel encoders" in captured.err
    assert "kiss-icp" in captured.out
    # nothing left to run is an error, naming why
    assert (
        main(
            [
                "replay",
                str(layouts["seed"]),
                "--frontends",
                "wheel",
                "--quiet",
                "--gt",
                str(layouts["gt_tum"]),
            ]
        )
        == 1
    )
    assert "no front-end left to run" in capsys.readouterr().err
