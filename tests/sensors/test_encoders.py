import math

import numpy as np
import pytest

from slamgym.sensors.encoders import WheelEncoders


def test_quantised_to_whole_ticks_from_reset():
    enc = WheelEncoders(4096)
    enc.reset(np.array([1.0, -2.0]))
    tick = 2 * math.pi / 4096
    out = enc.read(np.array([1.0 + 10.4 * tick, -2.0 - 3.6 * tick]))
    assert np.allclose(out, [10 * tick, -4 * tick])  # floor: counts whole edges only
    assert np.all(np.abs(out - [10.4 * tick, -3.6 * tick]) < tick)


@pytest.mark.parametrize("bad", [0, -5, 2.5])
def test_bad_tick_count_is_rejected(bad):
    with pytest.raises(ValueError, match="ticks_per_rev"):
        WheelEncoders(bad)


def test_read_is_numpys_floor_value_for_value_and_keeps_nan():
    enc = WheelEncoders(4096)
    zero = np.array([0.37, -1.9])
    enc.reset(zero)
    rng = np.random.default_rng(0)
    for angles in rng.uniform(-500.0, 500.0, (200, 2)):
        expected = np.floor((angles - zero) / enc.resolution) * enc.resolution
        np.testing.assert_array_equal(enc.read(angles), expected)
        np.testing.assert_array_equal(enc.read_pair(*angles.tolist()), expected)
    for bad in ([np.inf, 1.0], [2.0, -np.inf], [np.nan, np.nan]):
        expected = np.floor((np.array(bad) - zero) / enc.resolution) * enc.resolution
        np.testing.assert_array_equal(enc.read_pair(*bad), expected)
    out = enc.read(np.array([np.nan, 1.0]))  # a diverged joint reads as nan, not an exception
    assert math.isnan(out[0]) and out[1] == pytest.approx(1.0 - (-1.9), abs=enc.resolution)
