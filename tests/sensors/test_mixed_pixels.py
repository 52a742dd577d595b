"""Mixed pixels at depth edges (slamgym.sensors.mixed_pixels), against the footprint model's
predictions computed here, and in the hall: only pixels at depth edges change."""

import math

import numpy as np
import pytest

from slamgym.envs.slam_env import SlamEnv
from slamgym.realism import LidarRealism, Realism
from slamgym.sensors.mixed_pixels import EDGE_TOLERANCE_M, echoes

COLS = 1800
SPACING = 2 * math.pi / COLS
HALF = 0.5 * 3.0e-3  # 3.0 mrad beam
RHO = 0.5


def _scene(near_far: tuple[float, float], rows: int = 4000, edge: int = 900):
    """``rows`` copies of one ring looking at a step: range near_far[0] left of column
    ``edge``, near_far[1] from it on (inf = nothing), surfaces facing the sensor."""
    phi = np.arange(COLS) * SPACING
    d = np.stack([np.cos(phi), np.sin(phi), np.zeros(COLS)], axis=1)
    rays = np.zeros((rows, COLS, 6), np.float32)
    rays[:, :, 3:] = d
    true = np.where(np.arange(COLS) < edge, near_far[0], near_far[1]).astype(np.float32)
    true = np.repeat(true[None], rows, axis=0)
    normals = np.repeat((-d[None]).astype(np.float32), rows, axis=0)
    faces = np.zeros((rows, COLS), np.int64)
    rho = np.array([RHO, RHO], np.float32)
    return true, rays, normals, faces, rho


def _mix(true, rays, normals, faces, rho, seed=0, merge=1.0):
    uniform = np.random.default_rng(seed).random(true.shape)
    t_out = np.empty_like(true)
    energy = np.empty_like(true)
    t_static = np.where(np.isfinite(true), true, np.inf).astype(np.float32)
    echoes(
        true, rays, t_static, normals, faces, rho, uniform, True, HALF, SPACING, merge,
        EDGE_TOLERANCE_M, t_out, energy,
    )  # fmt: skip
    return t_out, energy


def test_a_close_step_gives_veil_points_at_the_predicted_rate_and_range():
    t1, t2 = 5.0, 5.5
    t_out, _ = _mix(*_scene((t1, t2)))
    edge_cols = t_out[:, 899:901]
    mixed = (edge_cols > t1 + 1e-4) & (edge_cols < t2 - 1e-4)
    assert (t_out[:, :899] == t1).all() and (t_out[:, 901:] == t2).all()
    assert mixed.sum(axis=1).max() == 1  # one spot at most reaches over a 3.5 mrad gap
    # the edge is uniform in the gap: a spot reaches over it with probability 2 h / spacing,
    # and then its share f on the other side is uniform on (0, 1/2)
    assert mixed.any(axis=1).mean() == pytest.approx(2 * HALF / SPACING, abs=0.03)
    e1, e2 = RHO / t1**2, RHO / t2**2
    f = np.linspace(0.0, 0.5, 20001)[1:]
    near_side = ((1 - f) * e1 * t1 + f * e2 * t2) / ((1 - f) * e1 + f * e2)
    far_side = ((1 - f) * e2 * t2 + f * e1 * t1) / ((1 - f) * e2 + f * e1)
    assert t_out[:, 899][mixed[:, 0]].mean() == pytest.approx(near_side.mean(), abs=0.005)
    assert t_out[:, 900][mixed[:, 1]].mean() == pytest.approx(far_side.mean(), abs=0.005)


def test_a_deep_step_reports_the_stronger_echo_never_a_point_between():
    t1, t2 = 5.0, 8.0  # 3 m apart: two separate echoes
    t_out, _ = _mix(*_scene((t1, t2)))
    edge_cols = t_out[:, 899:901]
    assert not ((edge_cols > t1) & (edge_cols < t2)).any()
    assert (t_out[:, 899] == t1).all()  # the near surface's echo always stays the stronger
    # the far column's spot takes the near echo when f e1 > (1 - f) e2, f uniform on (0, 1/2)
    e1, e2 = RHO / t1**2, RHO / t2**2
    f_min = e2 / (e1 + e2)
    predicted = (HALF / SPACING) * (0.5 - f_min) / 0.5
    assert (t_out[:, 900] == t1).mean() == pytest.approx(predicted, abs=0.02)


def test_a_spot_half_into_nothing_keeps_its_range_and_loses_energy():
    t_out, energy = _mix(*_scene((5.0, np.inf)))
    assert (t_out[:, :900] == 5.0).all()
    weak = energy[:, 899] < RHO / 25.0 * (1 - 1e-6)
    assert weak.mean() == pytest.approx(HALF / SPACING, abs=0.03)
    assert energy[:, 899].min() >= 0.5 * RHO / 25.0 * (1 - 1e-6)


def test_a_continuous_oblique_surface_mixes_nothing():
    """A wall at 80° incidence: the range grows fast from column to column, but every
    neighbour lies on the same plane."""
    rows = 50
    phi = np.radians(10.0) + np.arange(COLS) * SPACING * 0.01  # a narrow fan
    d = np.stack([np.cos(phi), np.sin(phi), np.zeros(COLS)], axis=1)
    n = np.array([-math.cos(math.radians(80.0)), -math.sin(math.radians(80.0)), 0.0])
    p0 = np.array([0.0, 3.0, 0.0])  # the plane n . (x - p0) = 0
    t = (n @ p0) / (d @ n)
    true, rays, normals, faces, rho = _scene((1.0, 1.0), rows=rows)
    rays[:, :, 3:] = d
    true[:] = t
    normals[:] = n
    t_out, _ = _mix(true, rays, normals, faces, rho)
    np.testing.assert_array_equal(t_out, true)


def test_in_the_hall_a_return_changes_only_towards_a_neighbour():
    """The same seed with and without mixed pixels (noise-free): a changed return lies between
    its own range and a neighbouring column's (or is lost, weakened at an edge into nothing),
    and most changes sit at depth jumps."""
    real = Realism.realistic().without("floor")
    scans = {}
    for mixed in (False, True):
        lidar = LidarRealism(**{**real.lidar.__dict__, "mixed_pixels": mixed})
        profile = Realism("t", lidar, real.tyres, real.imu)
        env = SlamEnv("Static", profile=profile, camera=False, lidar_noise_std=0.0)
        env.reset(seed=3)
        scans[mixed] = env.step(np.zeros(2, np.float32))[0]["lidar"].reshape(16, -1)
    off, on = scans[False], scans[True]
    rings, cols = np.nonzero(off != on)
    assert 30 < len(rings) < 0.1 * off.size
    own, v = off[rings, cols], on[rings, cols]
    ok = v == 0
    for nb in (off[rings, np.maximum(cols - 1, 0)], off[rings, np.minimum(cols + 1, COLS - 1)]):
        ok |= (v >= np.minimum(own, nb) - 0.003) & (v <= np.maximum(own, nb) + 0.003)
        ok |= (own == 0) & (np.abs(v - nb) < 0.003)  # a spot into nothing took its neighbour
    assert ok.mean() > 0.98
    left, right = off[rings, np.maximum(cols - 1, 0)], off[rings, np.minimum(cols + 1, COLS - 1)]
    jump = (np.abs(own - left) > 0.05) | (np.abs(own - right) > 0.05)
    assert jump.mean() > 0.7
