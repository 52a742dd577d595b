"""The filter's faster numpy idioms give exactly what the plain ones give."""

import numpy as np

from slamgym.evaluation.frontends.vineslam_pf.arrays import column_max, column_min, floor_int
from slamgym.evaluation.frontends.vineslam_pf.features import voxel_first


def test_floor_and_column_reductions_match_numpy():
    rng = np.random.default_rng(0)
    x = rng.normal(0.0, 20.0, (5000, 3))
    np.testing.assert_array_equal(floor_int(x / 0.3), np.floor(x / 0.3).astype(np.int64))
    np.testing.assert_array_equal(column_min(x), x.min(0))
    np.testing.assert_array_equal(column_max(x), x.max(0))


def test_voxel_first_is_uniques_first_index():
    rng = np.random.default_rng(1)
    for n, spread in ((1, 1.0), (50, 0.5), (20000, 30.0)):
        p = rng.normal(0.0, spread, (n, 3))
        p = np.concatenate([p, p[: n // 3]])  # repeated points: the first one wins
        k = np.floor(p / 0.3).astype(np.int64)
        k -= k.min(0)
        span = k.max(0) + 1
        key = (k[:, 0] * span[1] + k[:, 1]) * span[2] + k[:, 2]
        np.testing.assert_array_equal(voxel_first(p, 0.3), np.unique(key, return_index=True)[1])
    assert len(voxel_first(np.zeros((0, 3)), 0.3)) == 0
