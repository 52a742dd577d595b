"""Bench runs that survive: each run is saved the moment it ends, a killed bench loses only the
runs in flight and resumes to the tables an uninterrupted bench writes, Ctrl-C stops cleanly."""

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from slamgym.cli import main
from slamgym.evaluation.trajectory import read_tum

GRID = ["--scenarios", "Static", "--seeds", "0,1,2", "--laps", "0.02", "--frontends", "wheel"]


def _start(out: Path, *options: str) -> tuple[subprocess.Popen, Path]:
    """``slamgym bench`` in its own process group (what a terminal's Ctrl-C reaches), and the
    file its stderr goes to."""
    command = [sys.executable, "-m", "slamgym.cli", "bench", *options, "--out", str(out)]
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    err = out.with_name(out.name + ".err")
    with err.open("w") as f:
        proc = subprocess.Popen(
            command,
            start_new_session=True,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=f,
            preexec_fn=_interruptible,
        )
    return proc, err


def _interruptible() -> None:
    """Ctrl-C live in the child, as in a terminal: a test run started in the background by a
    non-interactive shell inherits SIGINT ignored, and Python then keeps it ignored."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _wait_for(condition, proc: subprocess.Popen, err: Path, what: str) -> None:
    deadline = time.monotonic() + 120.0
    while not condition():
        assert proc.poll() is None, f"the bench ended before {what}: {err.read_text()}"
        assert time.monotonic() < deadline, f"no {what} after 120 s: {err.read_text()}"
        time.sleep(0.05)


def _strict_json(path: Path):
    def no_nan(token):
        raise AssertionError(f"{path} holds {token}, which is not JSON")

    return json.loads(path.read_text(), parse_constant=no_nan)


def _tables(out: Path) -> tuple[list, str]:
    """results.json (per-seed records and the statistics over them) without the wall-clock
    timings, and results.md's Tables 4.1 / 4.2."""
    records = _strict_json(out / "results.json")
    for r in records:
        r.pop("seconds_per_scan", None)  # the one figure that differs between two runs of a grid
    return records, (out / "results.md").read_text().split("### ms per scan")[0]


def test_a_killed_bench_resumes_to_the_tables_of_an_uninterrupted_one(tmp_path):
    killed = tmp_path / "killed"
    proc, err = _start(killed, *GRID, "--workers", "1")
    runs = killed / "runs"
    try:
        _wait_for(lambda: any(runs.glob("*.json")), proc, err, "a run file")
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    saved = sorted(runs.glob("*.json"))
    assert 1 <= len(saved) < 3  # killed with runs to go
    for path in saved:
        run = _strict_json(path)
        assert run["settings"] == {
            "frontends": ["wheel"],
            "laps": 0.02,
            "profile": "realistic",
            "variation": "seeded",
            "sweep": None,
        }
        assert {r["frontend"] for r in run["records"]} == {"wheel"}
        for tum in (run["tum"]["ground_truth"], *run["tum"]["estimates"].values()):
            assert len(read_tum(killed / tum).stamps) > 10  # its TUM files are whole
    assert not list(killed.rglob(".*.tmp*"))  # nothing half written
    assert not (killed / "results.json").exists()

    written = {p: p.read_bytes() for p in saved}
    assert main(["bench", *GRID, "--workers", "1", "--out", str(killed), "--resume"]) == 0
    assert {p: p.read_bytes() for p in saved} == written  # the finished runs were not redone
    assert len(list(runs.glob("*.json"))) == 3

    whole = tmp_path / "whole"
    assert main(["bench", *GRID, "--workers", "1", "--out", str(whole)]) == 0
    assert _tables(killed) == _tables(whole)  # bit-equal figures
    per_seed = [r for r in _tables(whole)[0] if "kind" not in r]  # not the statistics
    assert len(per_seed) == 3 * 2  # seeds x deltas


def test_ctrl_c_stops_the_workers_and_says_how_to_resume(tmp_path):
    out = tmp_path / "out"
    options = ["--scenarios", "Static", "--seeds", "0,1", "--laps", "0.3", "--frontends", "wheel"]
    proc, err_file = _start(out, *options, "--workers", "2")

    def simulating():  # both workers are up and the grid's progress line has moved
        group = [p for p in Path("/proc").glob("[0-9]*") if _pgid(p) == proc.pid]
        return len(group) >= 3 and re.search(r" [1-9]\d*/\d+ sim s", err_file.read_text())

    _wait_for(simulating, proc, err_file, "two workers simulating")
    os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: to the whole group
    assert proc.wait(timeout=30) == 130
    err = err_file.read_text()
    command = (
        "slamgym bench --scenarios Static --frontends wheel --laps 0.3 --seeds 0,1 "
        f"--profile realistic --out {out} --workers 2 --resume"
    )
    assert f"resume with:\n  {command}\n" in err
    assert "Traceback" not in err
    with pytest.raises(ProcessLookupError):  # no worker outlived the bench
        os.killpg(proc.pid, 0)
    assert not list(out.rglob(".*.tmp*")) and not (out / "results.json").exists()


def _pgid(proc_dir: Path) -> int | None:
    try:
        return int((proc_dir / "stat").read_text().rsplit(")", 1)[1].split()[2])
    except (OSError, IndexError, ValueError):
        return None


def _run_file(out: Path, laps: float) -> Path:
    path = out / "runs" / "Static__seed0.json"
    path.parent.mkdir(parents=True)
    run = {
        "settings": {
            "frontends": ["wheel"], "laps": laps, "profile": "realistic", "variation": "seeded"
        },
        "scenario": "Static", "seed": 0, "records": [], "configs": {},
        "tum": {"ground_truth": "Static/ground_truth.tum", "estimates": {}},
    }  # fmt: skip
    path.write_text(json.dumps(run))
    return path


def test_resume_refuses_runs_made_with_other_settings(tmp_path, capsys):
    path = _run_file(tmp_path, laps=0.1)
    argv = ["bench", "--scenarios", "Static", "--frontends", "wheel,kiss-icp"]
    assert main([*argv, "--laps", "0.02", "--out", str(tmp_path), "--resume"]) == 1
    err = capsys.readouterr().err
    assert f"{path} was run with --frontends wheel --laps 0.1, this bench asks for " in err
    assert "--frontends wheel,kiss-icp --laps 0.02" in err
    assert not (tmp_path / "Static").exists()  # refused before any simulation

    assert main([*argv, "--laps", "0.1", "--out", str(tmp_path)]) == 1  # neither --resume
    assert "holds 1 finished run(s) of an earlier bench; pass --resume" in capsys.readouterr().err

    path.write_text("{half a file")
    assert main(["bench", "--scenarios", "Static", "--out", str(tmp_path), "--resume"]) == 1
    assert f"{path} is not a run file slamgym bench wrote" in capsys.readouterr().err
