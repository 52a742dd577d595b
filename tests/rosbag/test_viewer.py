"""`slamgym replay BAG --rerun FILE`: the recording read back with the Rerun SDK holds the run."""

from __future__ import annotations

import math

import numpy as np

from slamgym.cli import main
from slamgym.evaluation.frontends import make_frontend
from slamgym.evaluation.replay import replay
from slamgym.evaluation.viewer import PIECE, RerunLog
from slamgym.frontend import Frontend
from slamgym.trajectory import read_tum


def _timed(rows: dict, entity: str) -> list[dict]:
    """An entity's rows on the sim-time timeline (not its static ones: colour, width)."""
    return [r for r in rows[entity] if "sim_time" in r]


def _strip(rows: dict, prefix: str) -> np.ndarray:
    """A trajectory's points as last logged, its pieces joined (each starts at the last's end)."""
    pieces = sorted(
        (k for k in rows if k.startswith(prefix + "/")), key=lambda k: int(k.rsplit("/", 1)[1])
    )
    parts = [rows[k][-1]["LineStrips3D:strips"][0] for k in pieces]
    return np.concatenate([parts[0]] + [p[1:] for p in parts[1:]])


def test_replay_writes_a_recording_of_the_run(recorded, tmp_path, read_rrd, capsys):
    bag, log, _, env, _ = recorded
    out = tmp_path / "run.rrd"
    every = 7
    res = tmp_path / "res"
    argv = ["replay", str(bag), "--frontends", "wheel", "--quiet", "--out", str(res)]
    assert main([*argv, "--rerun", str(out), "--rerun-every", str(every)]) == 0
    scans = math.ceil(len(log) / every)  # the reset's scan, then every 7th
    assert f"{scans} scans logged to {out}" in capsys.readouterr().out
    rows = read_rrd(out)

    # the robot's ground-truth pose at every observation, on the sim-time timeline
    poses = _timed(rows, "/world/robot")
    assert len(poses) == len(log)
    for row, (_, info) in zip(poses, log):
        assert abs(row["sim_time"] - info["time"]) < 1e-6
        T = info["ground_truth"]["pose"]
        np.testing.assert_allclose(row["Transform3D:translation"][0], T[:3, 3], atol=1e-5)
        np.testing.assert_allclose(row["Transform3D:mat3x3"][0], T[:3, :3].T.ravel(), atol=1e-6)

    # the scans: every 7th, in the world frame, one point per return, coloured
    frames = _timed(rows, "/world/scan")
    assert len(frames) == scans
    for k, frame in enumerate(frames):
        obs, info = log[k * every]
        assert abs(frame["sim_time"] - info["time"]) < 1e-6
        pts = env.lidar_points(obs["lidar"])[0]  # none at the reset: no revolution yet
        positions = frame["Points3D:positions"].reshape(-1, 3)
        assert len(positions) == len(pts) and len(frame["Points3D:colors"]) == len(pts)
        T = info["ground_truth"]["pose"] @ env.extrinsics["lidar"]
        np.testing.assert_allclose(positions, pts @ T[:3, :3].T + T[:3, 3], atol=1e-3)
    assert min(len(f["Points3D:positions"]) for f in frames[1:]) > 10000
    # coloured by intensity: returns of equal reflectivity share a colour
    obs, _ = log[every]
    intensity = obs["lidar_intensity"][obs["lidar"] > 0]
    colors = frames[1]["Points3D:colors"]
    assert len(np.unique(intensity)) > 5
    for value in np.unique(intensity)[:5]:
        assert len(np.unique(colors[intensity == value])) == 1

    # the ground truth and the wheel front-end's estimate as strips growing step by step
    gt = _strip(rows, "/world/trajectory/ground_truth")
    want = np.array([info["ground_truth"]["pose"][:3, 3] for _, info in log])
    np.testing.assert_allclose(gt, want, atol=1e-5)
    assert len(_timed(rows, "/world/trajectory/ground_truth/0")) == min(PIECE, len(log))
    # the estimate (odom<-base_link, as scored) put in the world at the start pose
    estimate = read_tum(res / "Ramp30" / "wheel.tum")
    start = log[0][1]["ground_truth"]["pose"]
    want = estimate.poses[:, :3, 3] @ start[:3, :3].T + start[:3, 3]
    wheel = _strip(rows, "/world/trajectory/wheel")
    np.testing.assert_allclose(wheel, want, atol=1e-4)
    assert np.linalg.norm(wheel[-1] - gt[-1]) > 0.1  # the wheels' drift on the ramp shows
    assert not any(k.startswith("/world/loop_closures") for k in rows)  # the wheel closes none


class ClosingWheel(Frontend):
    """The wheel front-end, reporting two closures back to the start: one right (0.1 s on,
    identity: the robot has barely moved) and, after 5.5 s, one false (identity again)."""

    name = "closing-wheel"

    def __init__(self):
        self.wheel = make_frontend("wheel")

    def reset(self, spec):
        self.wheel.reset(spec)
        self.stamps = []

    def update(self, obs, time):
        self.stamps.append(time)
        return self.wheel.update(obs, time)

    def config(self):
        return {"name": self.name}

    def loop_closures(self):
        out = [] if len(self.stamps) < 2 else [(self.stamps[0], self.stamps[1], np.eye(4))]
        if self.stamps[-1] - self.stamps[0] > 5.5:
            out.append((self.stamps[0], self.stamps[50], np.eye(4)))
        return out


def test_loop_closures_are_segments_coloured_by_the_bench_verdict(recorded, tmp_path, read_rrd):
    bag, log, _, _, _ = recorded
    out = tmp_path / "closures.rrd"
    with RerunLog(out, every=10) as viewer:
        result = replay(bag, {"closing-wheel": ClosingWheel()}, progress=False, viewer=viewer)
    (record,) = [r for r in result["records"] if r["delta_m"] == 10.0]
    assert (record["loop_closures"], record["false_closures"]) == (2, 1)
    rows = read_rrd(out)["/world/loop_closures/closing-wheel"]
    # logged when the count changes: the first scan has none, then one, then two
    assert [len(r["LineStrips3D:strips"]) for r in rows] == [1, 2]
    assert abs(rows[0]["sim_time"] - log[10][1]["time"]) < 1e-6
    assert abs(rows[1]["sim_time"] - log[60][1]["time"]) < 1e-6  # past 5.5 s: the next scan
    last = rows[-1]
    gt = [info["ground_truth"]["pose"][:3, 3] for _, info in log]
    for segment, (i, j) in zip(last["LineStrips3D:strips"], [(0, 1), (0, 50)]):
        np.testing.assert_allclose(segment, [gt[i], gt[j]], atol=1e-5)
    green, red = (int.from_bytes(bytes(c) + b"\xff", "big") for c in ((40, 220, 40), (255, 30, 30)))
    assert list(last["LineStrips3D:colors"]) == [green, red]
