"""benchmarks/reference_sensitivity.py: its two reference errors give the metric what the
geometry predicts (a straight drive scored against itself)."""

import json
import math

import numpy as np
import pytest
from bench_scripts import load_script

from slamgym.evaluation.metrics import evaluate
from slamgym.trajectory import Trajectory

sensitivity = load_script("reference_sensitivity")


def circle(radius=10.0, speed=0.5, dt=0.1):
    """A drive once round a circle, heading along it (poses 5 cm apart)."""
    t = np.arange(0.0, 2 * math.pi * radius / speed, dt)
    a = speed * t / radius
    xyz = np.column_stack([radius * np.sin(a), radius * (1 - np.cos(a)), np.zeros_like(a)])
    quat = np.column_stack([np.zeros_like(a), np.zeros_like(a), np.sin(a / 2), np.cos(a / 2)])
    return Trajectory.from_xyz_quat(t, xyz, quat)


def test_a_turned_frame_adds_its_chord_to_every_relative_translation():
    """A frame turned by theta about z (a body-frame rotation conjugates the relative motion)
    turns each pair's translation, the chord of a 10 m arc of the 10 m circle (2 x 10 sin 0.5 m),
    by theta: its error is 2 sin(theta / 2) times the chord; RRE stays 0."""
    gt = circle()
    chord = 20 * math.sin(0.5)
    for degrees in (0.5, 2.0):
        r = evaluate(gt, sensitivity.rotated_body(gt, "z", degrees), 10.0)
        expected = 100 * 2 * math.sin(math.radians(degrees) / 2) * chord / 10
        assert r.rte_pct == pytest.approx(expected, rel=0.01)
        assert r.rre_deg_per_m == pytest.approx(0.0, abs=1e-9)
        assert r.ate_m == pytest.approx(0.0, abs=1e-9)  # the positions did not move


def test_a_late_clock_reads_the_truth_further_along():
    gt = circle()
    late = sensitivity.read_late(gt, 0.05)
    # 0.5 m/s x 50 ms = 25 mm further along (a 5 cm step interpolated half-way: the chord of
    # 2.5 mm of arc), except at the end (clamped to the last pose)
    step = np.linalg.norm(late.positions[:-1] - gt.positions[:-1], axis=1)
    np.testing.assert_allclose(step, 0.025, rtol=1e-4)
    np.testing.assert_array_equal(late.positions[-1], gt.positions[-1])


def test_cli_scores_a_run_folder(tmp_path, capsys):
    gt = circle()
    folder = tmp_path / "Static"
    folder.mkdir()
    rows = np.column_stack([gt.stamps, gt.positions, gt.quat_xyzw])
    np.savetxt(folder / "ground_truth.tum", rows)
    np.savetxt(folder / "mine.tum", rows)
    out = sensitivity.main(
        ["--run", str(tmp_path), "--frontend", "mine", "--angles", "1", "--offsets", "0.01"]
    )
    assert [r["case"] for r in out] == [
        "as run",
        "frame x 1 deg",
        "frame y 1 deg",
        "frame z 1 deg",
        "clock 10 ms",
    ]
    assert out[0]["rte_pct"] == 0.0 and out[3]["rte_pct"] == pytest.approx(1.67, abs=0.02)
    assert json.loads(capsys.readouterr().out.splitlines()[0])["case"] == "as run"
    with pytest.raises(SystemExit, match="other.tum not found"):
        sensitivity.main(["--run", str(tmp_path), "--frontend", "other"])
