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
