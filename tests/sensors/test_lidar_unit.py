"""LidarUnit's compiled loops against the plain numpy they stand for."""

import numpy as np
import pytest

from slamgym.sensors.lidar_unit import _MIN_COS, _fill_rays, _measure, calibrated_reflectivity
from slamgym.sensors.mixed_pixels import echoes


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_fill_rays_is_origin_plus_height_and_the_lasers_directions():
    rng = np.random.default_rng(0)
    R, C = 16, 60
    el, az = rng.uniform(-0.3, 0.3, R), rng.uniform(-0.01, 0.01, R)
    coef = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], 1)
    h = rng.uniform(-0.012, 0.012, R)
    w = _unit(rng.normal(size=(C, 3)) * [0.05, 0.05, 1.0])
    u = _unit(np.cross(w, rng.normal(size=(C, 3))))
    origins = rng.uniform(-20, 20, (C, 3))
    out = np.empty((R, C, 6), np.float32)
    _fill_rays(coef, h, origins, u, w, out)
    v = np.cross(w, u)
    dirs = coef[:, 0, None, None] * u + coef[:, 1, None, None] * v + coef[:, 2, None, None] * w
    np.testing.assert_allclose(out[..., :3], origins + h[:, None, None] * w, atol=1e-5)
    np.testing.assert_allclose(out[..., 3:], dirs, atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(out[..., 3:], axis=-1), 1.0, atol=1e-6)


@pytest.mark.parametrize("incidence", [False, True])
@pytest.mark.parametrize("threshold", [0.0, 1e-5])
@pytest.mark.parametrize("resolution", [0.0, 0.002])
def test_measure_is_the_numpy_echo_model(incidence, threshold, resolution):
    rng = np.random.default_rng(1)
    R, C = 16, 300
    true = rng.uniform(0.5, 120.0, (R, C)).astype(np.float32)
    true[rng.random((R, C)) < 0.1] = np.inf
    t_static = np.where(rng.random((R, C)) < 0.1, true + 1.0, true).astype(np.float32)
    rays = np.zeros((R, C, 6), np.float32)
    rays[..., 3:] = _unit(rng.normal(size=(R, C, 3)))
    normals = _unit(rng.normal(size=(R, C, 3))).astype(np.float32)
    faces = rng.integers(0, 5, (R, C))
    rho = rng.uniform(0.1, 0.9, 6).astype(np.float32)  # the last: moving geoms
    noise = rng.standard_normal((R, C)).astype(np.float32)
    offsets = rng.normal(0, 0.01, R).astype(np.float32)
    out = np.empty((R, C), np.float32)
    lo, hi = np.float32(0.9), np.float32(100.0)
    t_echo, energy = np.empty_like(true), np.empty_like(true)
    echoes(
        true, rays, t_static, normals, faces, rho, np.zeros((R, C)), False, 1.5e-3,
        2 * np.pi / C, 1.0, 0.01, t_echo, energy,
    )  # fmt: skip
    np.testing.assert_array_equal(t_echo, true)  # without mixing the echo is the hit
    _measure(
        true, t_echo, energy, rays, t_static, normals, faces, noise, offsets, np.float32(0.02),
        True, incidence, threshold, np.float32(resolution), lo, hi, out,
    )  # fmt: skip

    person = np.isfinite(true) & (true < t_static)
    cos = np.maximum(np.abs(np.einsum("rck,rck->rc", normals, rays[..., 3:])), _MIN_COS)
    cos = np.where(person, 1.0, cos)
    sigma = 0.02 / cos if incidence else np.full((R, C), 0.02)
    r = true.astype(np.float64) + offsets[:, None] + noise * sigma
    if resolution:
        r = np.round(r / resolution) * resolution
    reflect = np.where(person, rho[-1], rho[faces])
    weak = (reflect * cos < threshold * true.astype(np.float64) ** 2) if threshold else False
    expected = np.where(np.isfinite(true) & ~weak & (r >= lo) & (r <= hi), r, 0.0)
    kept = expected > 0
    assert kept.mean() > 0.3 and (~kept).mean() > 0.05  # both outcomes occur
    np.testing.assert_array_equal(out > 0, kept)
    diff = np.abs(out[kept] - expected[kept])
    # float32 sums against float64 ones: a range on a half step may round to its neighbour
    assert (diff > 1e-5 * expected[kept]).mean() < 0.002
    assert diff.max() <= resolution + 1e-5 * expected.max()


def test_calibrated_reflectivity_is_rint_of_100_e_r2_in_float32():
    """The compiled loop against the formula in numpy: rint(100 e r²) in float32, clipped to
    0..255, 0 where there is no return (misses, and returns the driver dropped)."""
    rng = np.random.default_rng(0)
    for _ in range(20):
        t = rng.uniform(0.5, 120.0, (16, 1800)).astype(np.float32)
        t[rng.random(t.shape) < 0.1] = np.inf
        e = (rng.uniform(0.0, 1.6, t.shape) / np.square(t)).astype(np.float32)
        e[~np.isfinite(t)] = 0.0
        e[1, :10] = 10.0 / np.square(t[1, :10])  # above 255: clipped
        ranges = np.where(np.isfinite(t) & (rng.random(t.shape) > 0.05), t, 0).astype(np.float32)
        with np.errstate(invalid="ignore", over="ignore"):
            value = np.rint(100.0 * e * np.square(t, dtype=np.float32))
        expected = np.where(ranges > 0, np.clip(value, 0, 255), 0).astype(np.uint8)
        got = calibrated_reflectivity(ranges, t, e)
        assert got.dtype == np.uint8
        np.testing.assert_array_equal(got, expected)
        assert (got[1, :10][ranges[1, :10] > 0] == 255).all()
