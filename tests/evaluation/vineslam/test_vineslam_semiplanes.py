"""Semiplanes: RANSAC finds the room's planes, hulls bound them, same-plane views merge."""

import math

import numpy as np
import pytest

from slamgym.evaluation.frontends.vineslam_pf.semiplanes import (
    SemiplaneError,
    SemiplaneMap,
    fit_semiplanes,
    hulls_overlap,
    same_plane,
)


def _patch(rng, x0, x1, y0, y1, z=0.0, n=600, noise=0.01):
    p = np.c_[rng.uniform(x0, x1, n), rng.uniform(y0, y1, n), np.full(n, z)]
    return p + rng.normal(0.0, noise, p.shape)


def test_ransac_finds_floor_and_wall_with_hulls():
    rng = np.random.default_rng(0)
    floor = _patch(rng, 0.0, 6.0, -2.0, 2.0, n=1500)
    wall = _patch(rng, -2.0, 2.0, 0.0, 3.0, n=800)[:, [2, 0, 1]] + [6.0, 0.0, 0.0]  # x = 6
    clutter = rng.uniform([0, -2, 0], [6, 2, 3], (150, 3))
    planes = fit_semiplanes(np.concatenate([floor, wall, clutter]), rng, max_planes=4)
    assert len(planes) >= 2
    f, w = planes[0], planes[1]
    assert abs(f.normal[2]) > math.cos(math.radians(1.0))
    assert abs(f.offset * np.sign(f.normal[2])) < 0.01
    assert abs(w.normal[0]) > math.cos(math.radians(1.0))
    assert abs(abs(w.offset) - 6.0) < 0.01
    # the floor's hull spans its 6 m x 4 m patch
    assert f.area == pytest.approx(24.0, rel=0.05)
    assert f.n_points >= 1450


def test_overlap_and_merge():
    rng = np.random.default_rng(1)
    a = fit_semiplanes(_patch(rng, 0.0, 4.0, 0.0, 2.0), rng, max_planes=1)[0]
    b = fit_semiplanes(_patch(rng, 3.0, 8.0, 0.0, 2.0, z=0.03), rng, max_planes=1)[0]
    far = fit_semiplanes(_patch(rng, 10.0, 12.0, 0.0, 2.0), rng, max_planes=1)[0]
    high = fit_semiplanes(_patch(rng, 0.0, 4.0, 0.0, 2.0, z=1.0), rng, max_planes=1)[0]
    assert hulls_overlap(a, b)
    assert not hulls_overlap(a, far, margin=0.5)
    assert hulls_overlap(a, far, margin=6.5)
    m = SemiplaneMap()
    m.add(a)
    m.add(high)  # parallel but 1 m above: a separate plane
    assert len(m) == 2
    m.add(b)  # same floor, overlapping: merged with a
    assert len(m) == 2
    merged = max(m.planes, key=lambda p: p.n_points)
    assert merged.n_points == a.n_points + b.n_points
    assert merged.area == pytest.approx(16.0, rel=0.05)  # 0..8 x 0..2
    assert abs(merged.offset * np.sign(merged.normal[2]) - 0.015) < 0.01


def test_bad_input():
    with pytest.raises(SemiplaneError, match="points"):
        fit_semiplanes(np.zeros((10, 2)), np.random.default_rng(0))


def test_planes_from_fewer_than_three_rings_are_dropped():
    rng = np.random.default_rng(2)
    floor = _patch(rng, 0.0, 6.0, -2.0, 2.0, n=1200)
    many = rng.integers(0, 6, len(floor))  # a surface: six rings cross it
    two = rng.integers(7, 9, len(floor))  # one sensor-height band of rings 7 and 8
    assert len(fit_semiplanes(floor, rng, max_planes=1, rings=many)) == 1
    assert fit_semiplanes(floor, rng, max_planes=1, rings=two) == []
    with pytest.raises(SemiplaneError, match="rings"):
        fit_semiplanes(floor, rng, rings=two[:10])


def test_find_matches_the_pairwise_test():
    """SemiplaneMap.find (all normals and distances at once) picks what same_plane picks."""
    rng = np.random.default_rng(3)
    m = SemiplaneMap()
    for k in range(12):  # floors at several heights and tilts, some overlapping
        z = 0.1 * (k % 4)
        p = _patch(rng, 2.0 * k, 2.0 * k + 3.0, 0.0, 2.0, z=z)
        p[:, 2] += 0.02 * (k % 3) * p[:, 0]
        m.planes.extend(fit_semiplanes(p, rng, max_planes=1))
    cfg = m.match
    hits = 0
    for q in m.planes[::2]:
        expected = [
            i
            for i, p in enumerate(m.planes)
            if same_plane(p, q, cfg.max_angle, cfg.max_distance, cfg.margin)
        ]
        assert m.find(q) == expected
        hits += len(expected)
    assert hits > len(m.planes[::2])  # some besides itself
