"""Front-ends of a user's own, by name wherever a front-end name is taken: the README's example
and its command, an installed package's entry point in worker processes, replay, the wrapper."""

import json
import math
import os
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from slamgym.cli import main
from slamgym.evaluation.frontends.wheel import WheelOdometry
from slamgym.evaluation.wrappers import make_frontends

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = "examples.my_frontend:make"
ENV = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}


def _records(out: Path, frontend: str) -> list[dict]:
    records = json.loads((out / "results.json").read_text())
    # the per-seed records (the statistics over seeds follow them, with a "kind")
    return [r for r in records if "kind" not in r and r["frontend"] == frontend]


def test_the_readme_shows_the_example_file_as_it_is():
    readme = (ROOT / "README.md").read_text()
    code = (ROOT / "examples" / "my_frontend.py").read_text().split('"""', 2)[2].strip()
    assert f"```python\n{code}\n```" in readme


def test_the_readme_command_benchmarks_the_example(tmp_path):
    (line,) = [
        line
        for line in (ROOT / "README.md").read_text().splitlines()
        if line.startswith("slamgym bench") and EXAMPLE in line
    ]
    argv = shlex.split(line)
    argv[argv.index("--laps") + 1] = "0.05"  # the command as printed, on a short drive
    script = Path(sys.executable).with_name("slamgym")  # the installed command, as a user runs it
    done = subprocess.run(
        [str(script), *argv[1:], "--out", str(tmp_path)], cwd=ROOT, env=ENV,
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    scenarios = argv[argv.index("--scenarios") + 1].split(",")
    mine = _records(tmp_path, EXAMPLE)
    assert sorted((r["scenario"], r["delta_m"]) for r in mine) == sorted(
        (s, d) for s in scenarios for d in (10.0, 1.0)
    )
    for r in mine:
        assert math.isfinite(r["ate_m"]) and r["ate_m"] < 1.0, r  # real poses, not a stand-in
    for scenario in scenarios:
        assert (tmp_path / scenario / "examples.my_frontend_make.tum").stat().st_size > 1000
    config = json.loads((tmp_path / "config.json").read_text())
    assert config["frontends"][scenarios[0]][EXAMPLE]["name"] == "wheel-imu"


PACKAGE = """
from slamgym.evaluation.frontends.wheel import WheelOdometry


def make():
    return WheelOdometry()
"""


def test_an_installed_entry_point_runs_in_worker_processes(tmp_path):
    site = tmp_path / "site"  # a package as pip would install it: module and dist-info
    info = site / "my_slam-1.0.dist-info"
    info.mkdir(parents=True)
    (site / "my_slam.py").write_text(PACKAGE)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: my-slam\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[slamgym.frontends]\nmy-wheel = my_slam:make\n")
    out = tmp_path / "out"
    options = ["--scenarios", "Static", "--seeds", "0,1", "--laps", "0.02", "--workers", "2"]
    done = subprocess.run(
        [sys.executable, "-m", "slamgym.cli", "bench", *options, "--frontends", "wheel,my-wheel",
         "--out", str(out)],
        cwd=tmp_path, env={**ENV, "PYTHONPATH": str(site)}, capture_output=True, text=True,
        timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr

    def figures(frontend):
        return [
            {k: v for k, v in r.items() if k not in ("frontend", "seconds_per_scan")}
            for r in _records(out, frontend)
        ]

    assert {r["seed"] for r in figures("my-wheel")} == {0, 1}
    assert figures("my-wheel") == figures("wheel")  # the same odometry, made in each worker


def test_replay_takes_a_plugin_by_name(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)  # the example imports from the working directory, as in the README
    monkeypatch.setattr(sys, "path", list(sys.path))  # which the CLI puts on sys.path
    bag, out = tmp_path / "bag", tmp_path / "out"
    assert main(["record", "Static", str(bag), "--laps", "0.02", "--quiet"]) == 0
    argv = ["replay", str(bag), "--frontends", f"wheel,{EXAMPLE}", "--quiet", "--out", str(out)]
    assert main(argv) == 0
    (record,) = [r for r in _records(out, EXAMPLE) if r["delta_m"] == 1.0]
    assert math.isfinite(record["ate_m"])
    assert (out / "Static" / "examples.my_frontend_make.tum").exists()


def test_the_wrapper_makes_front_ends_from_names(monkeypatch):
    monkeypatch.syspath_prepend(str(ROOT))
    from examples.my_frontend import WheelImu

    made = make_frontends(["wheel", EXAMPLE])
    assert isinstance(made["wheel"], WheelOdometry) and isinstance(made[EXAMPLE], WheelImu)
    mine = WheelImu()
    assert make_frontends({"mine": mine, "odometry": "wheel"})["mine"] is mine
    assert list(make_frontends("wheel")) == ["wheel"]
    with pytest.raises(ValueError, match="'wheel' named twice"):
        make_frontends(["wheel", "wheel"])
    with pytest.raises(ValueError, match="unknown front-end 'teleport'"):
        make_frontends(["teleport"])
