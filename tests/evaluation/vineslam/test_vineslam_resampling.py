"""ESS and systematic resampling."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.vineslam_pf.resampling import (
    ResamplingError,
    effective_sample_size,
    systematic_resample,
)


def test_ess_limits():
    assert effective_sample_size(np.ones(50)) == pytest.approx(50.0)
    assert effective_sample_size(np.r_[1.0, np.zeros(49)]) == pytest.approx(1.0)
    # two equal particles and the rest negligible
    assert effective_sample_size(np.r_[1.0, 1.0, np.full(48, 1e-12)]) == pytest.approx(2.0, 1e-6)


def test_systematic_counts_are_floor_or_ceil():
    rng = np.random.default_rng(0)
    w = rng.random(200) ** 4
    n = len(w)
    expected = n * w / w.sum()
    for _ in range(20):
        counts = np.bincount(systematic_resample(w, rng), minlength=n)
        assert counts.sum() == n
        assert np.all(counts >= np.floor(expected) - 1e-9)
        assert np.all(counts <= np.ceil(expected) + 1e-9)


def test_systematic_unbiased():
    rng = np.random.default_rng(1)
    w = np.array([0.5, 0.3, 0.15, 0.05])
    counts = sum(np.bincount(systematic_resample(w, rng), minlength=4) for _ in range(2000))
    np.testing.assert_allclose(counts / counts.sum(), w, atol=0.01)


@pytest.mark.parametrize("bad", [[], [0.0, 0.0], [1.0, -0.1], [1.0, np.nan]])
def test_bad_weights(bad):
    with pytest.raises(ResamplingError, match="weights"):
        effective_sample_size(np.array(bad))
