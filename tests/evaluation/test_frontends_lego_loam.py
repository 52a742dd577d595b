"""lego-loam front-end: registry, protocol, and a drive through the synthetic room."""

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from slamgym.evaluation.frontends import BENCHMARK_FRONTENDS, make_frontend

_spec = importlib.util.spec_from_file_location(
    "loam_room", Path(__file__).parent / "loam" / "conftest.py"
)
room = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(room)

EMPTY = {"lidar": np.zeros((16, 1800), np.float32), "imu": np.zeros((20, 10), np.float32)}


def test_registered_and_in_the_bench_defaults():
    from slamgym.frontend import frontend_names

    assert "lego-loam" in frontend_names() and "lego-loam" in BENCHMARK_FRONTENDS


def test_config_and_protocol_errors():
    fe = make_frontend("lego-loam")
    with pytest.raises(RuntimeError, match="before reset"):
        fe.update(EMPTY, 0.0)
    fe.reset(room.SPEC)
    cfg = json.loads(json.dumps(fe.config()))
    assert cfg["mapping_interval"] == 0.3 and cfg["odometry"]["name"] == "lidar-inertial"
    np.testing.assert_array_equal(fe.update(EMPTY, 0.0), np.eye(4))
    with pytest.raises(ValueError, match="keyframe_distance"):
        make_frontend("lego-loam", keyframe_distance=0.0)


def test_drive_through_the_room():
    """2.4 m and 17 deg in 30 scans (0.8 m/s, 0.1 rad/s, 2 cm range noise): mapped every third
    scan, keyframes every 0.3 m; end error < 2 cm (measured 7 mm)."""
    rng = np.random.default_rng(0)
    fe = make_frontend("lego-loam")
    fe.reset(room.SPEC)
    fe.update(EMPTY, 0.0)
    T0 = room.pose(-2.0, -1.0, yaw=0.3)
    T = T0.copy()
    twist = (0.8, 0.0, 0.0, 0.0, 0.0, 0.1)
    step = room.body_motion(twist, 0.1)[0]
    for k in range(30):
        ranges, _ = room.scan(T, twist if k else (0.0,) * 6, noise=0.02, rng=rng)
        est = fe.update({**EMPTY, "lidar": ranges}, 0.1 * (k + 1))
        if k:
            T = T @ step
    truth = np.linalg.inv(T0) @ T
    assert np.linalg.norm(est[:3, 3] - truth[:3, 3]) < 0.02
    assert 5 <= len(fe.keyframes) <= 10
    assert fe.last_registration.updated and not fe.last_registration.degenerate
    assert fe.loop_closures() == []  # off by default, as in LeGO-LOAM


def test_loop_closure_option_runs_end_to_end(monkeypatch):
    """With ``loop_closure=True`` (and LeGO-LOAM's 30 s gap shortened to 1 s so a short drive
    revisits): a drive out and back closes on an early keyframe, the graph and the local map
    take the correction, and the estimate stays on the truth."""
    from slamgym.evaluation.frontends.lego import loop_closure

    monkeypatch.setattr(loop_closure, "TIME_GAP", 1.0)
    rng = np.random.default_rng(1)
    fe = make_frontend("lego-loam", loop_closure=True)
    fe.reset(room.SPEC)
    fe.update(EMPTY, 0.0)
    T0 = room.pose(-2.0, -1.0, yaw=0.3)
    T = T0.copy()
    out = room.body_motion((0.8, 0.0, 0.0, 0.0, 0.0, 0.0), 0.1)[0]
    back = np.linalg.inv(out)
    for k in range(40):
        twist = (0.8 if k < 20 else -0.8, 0.0, 0.0, 0.0, 0.0, 0.0) if k else (0.0,) * 6
        ranges, _ = room.scan(T, twist, noise=0.02, rng=rng)
        est = fe.update({**EMPTY, "lidar": ranges}, 0.1 * (k + 1))
        if k:
            T = T @ (out if k < 20 else back)
    truth = np.linalg.inv(T0) @ T
    assert len(fe.loop_closures()) >= 1
    stamp_i, stamp_j, T_ij = fe.loop_closures()[0]
    assert stamp_i < stamp_j and T_ij.shape == (4, 4)
    assert np.linalg.norm(est[:3, 3] - truth[:3, 3]) < 0.05


def test_imu_attitude_is_read_when_the_imu_reports_one():
    """A level IMU orientation (w = 1) gives the map's up; all-zero samples (no estimate) and
    ``imu_attitude_weight=0`` read none."""
    imu = np.zeros((20, 10), np.float32)
    imu[:, 6] = 1.0
    ranges, _ = room.scan(room.pose(-2.0, -1.0, yaw=0.3))
    fe = make_frontend("lego-loam")
    fe.reset(room.SPEC)
    fe.update({"lidar": ranges, "imu": imu}, 0.1)
    np.testing.assert_allclose(fe._up_map, [0.0, 0.0, 1.0], atol=1e-12)
    assert fe.config()["imu_attitude_weight"] == 0.002
    for kw, samples in (({}, np.zeros((20, 10), np.float32)), ({"imu_attitude_weight": 0}, imu)):
        fe = make_frontend("lego-loam", **kw)
        fe.reset(room.SPEC)
        fe.update({"lidar": ranges, "imu": samples}, 0.1)
        assert fe._up_map is None
