"""`--rerun` on `slamgym drive` and `slamgym bench`: recordings read back with the Rerun SDK;
off by default, where rerun is never imported."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np

from slamgym.cli import main


def _timed(rows: dict, entity: str) -> list[dict]:
    """An entity's rows on the sim-time timeline (not its static ones: colour, width)."""
    return [r for r in rows[entity] if "sim_time" in r]


def _path_length(rows: dict, prefix: str) -> tuple[int, float]:
    """(points, length in m) of a trajectory as last logged, its pieces joined."""
    keys = [k for k in rows if k.startswith(prefix + "/")]
    pieces = [rows[k][-1]["LineStrips3D:strips"][0] for k in keys]
    points = sum(len(p) for p in pieces) - (len(pieces) - 1)  # pieces share their ends
    return points, sum(float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) for p in pieces)


def test_drive_writes_a_recording(tmp_path, read_rrd, capsys):
    out, report = tmp_path / "drive.rrd", tmp_path / "drive.json"
    argv = ["drive", "Static", "--laps", "0.005", "--quiet", "--json", str(report)]
    assert main([*argv, "--rerun", str(out), "--rerun-every", "4"]) == 0
    steps = json.loads(report.read_text())["steps"]
    scans = math.ceil((steps + 1) / 4)  # the reset's observation, then every step's
    assert f"{scans} scans logged to {out}" in capsys.readouterr().out
    rows = read_rrd(out)
    assert len(_timed(rows, "/world/scan")) == scans
    assert min(len(r["Points3D:positions"]) for r in _timed(rows, "/world/scan")[1:]) > 10000
    times = [r["sim_time"] for r in _timed(rows, "/world/robot")]
    assert len(times) == steps + 1
    np.testing.assert_allclose(np.diff(times), 0.1, atol=1e-6)  # sim time, one LiDAR period
    points, length = _path_length(rows, "/world/trajectory/ground_truth")
    assert points == steps + 1
    distance = json.loads(report.read_text())["distance_m"]
    assert distance > 1.0 and abs(length - distance) < 1e-3  # the report's ground-truth path
    assert not [k for k in rows if k.startswith("/world/loop_closures")]
    assert {k for k in rows if k.startswith("/world/trajectory/")} <= {
        f"/world/trajectory/ground_truth/{i}" for i in range(10)
    }  # drive runs no front-end


def test_bench_of_one_run_writes_a_recording(tmp_path, read_rrd):
    out = tmp_path / "bench.rrd"
    argv = ["bench", "--scenarios", "Static", "--frontends", "wheel", "--laps", "0.005"]
    assert main([*argv, "--out", str(tmp_path / "res"), "--rerun", str(out)]) == 0
    rows = read_rrd(out)
    gt_points, gt_length = _path_length(rows, "/world/trajectory/ground_truth")
    wheel_points, wheel_length = _path_length(rows, "/world/trajectory/wheel")
    steps = len(_timed(rows, "/world/robot"))
    assert gt_points == wheel_points == steps > 20
    assert len(_timed(rows, "/world/scan")) == math.ceil(steps / 10)  # the default: every 10th scan
    records = json.loads((tmp_path / "res" / "results.json").read_text())
    assert {r["frontend"] for r in records} == {"wheel"}
    assert abs(wheel_length - gt_length) < 0.05 * gt_length  # the wheels on a flat floor


def test_rerun_refuses_what_it_cannot_log(tmp_path, capsys, monkeypatch):
    res = ["--out", str(tmp_path / "res"), "--rerun", str(tmp_path / "x.rrd")]
    assert main(["bench", "--scenarios", "Static,Ramp15", *res]) == 1
    assert "--rerun logs one run" in capsys.readouterr().err
    assert main(["bench", "--scenarios", "Static", "--seeds", "0,1", *res]) == 1
    assert "seed(s) 0,1" in capsys.readouterr().err
    assert main(["bench", "--scenarios", "Static", "--ray", *res]) == 1
    assert "--ray" in capsys.readouterr().err
    assert main(["drive", "Static,Ramp15", "--rerun", str(tmp_path / "x.rrd")]) == 1
    assert "--rerun records one scenario, got 2" in capsys.readouterr().err
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["drive", "Static", "--rerun"]) == 1  # spawning a viewer needs a display
    assert "no display here" in capsys.readouterr().err
    assert not (tmp_path / "x.rrd").exists() and not (tmp_path / "res").exists()


def test_without_rerun_rerun_is_never_imported(tmp_path):
    code = (
        "import sys\n"
        "from slamgym.cli import main\n"
        "assert main(['drive', 'Static', '--laps', '0.003', '--quiet']) == 0\n"
        "assert main(['bench', '--scenarios', 'Static', '--frontends', 'wheel', '--laps',"
        f" '0.003', '--out', {str(tmp_path / 'res')!r}]) == 0\n"
        "names = ('rerun', 'slamgym.evaluation.viewer')\n"
        "loaded = sorted(m for m in sys.modules if m.startswith(names))\n"
        "print('LOADED', loaded)\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "LOADED []" in run.stdout
