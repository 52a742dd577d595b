"""check_physics and PhysicsCheck: a diverged state is an error naming what went wrong."""

import mujoco
import numpy as np
import pytest

from slamgym.physics import PhysicsCheck, PhysicsError, check_physics, warning_counts

XML = "<mujoco><worldbody><body><freejoint/><geom size='.1'/></body></worldbody></mujoco>"


@pytest.fixture
def data():
    model = mujoco.MjModel.from_xml_string(XML)
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    return d


@pytest.mark.parametrize("array, index", [("qpos", 2), ("qvel", 5)])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_state_is_an_error(data, array, index, bad):
    check = PhysicsCheck(data)
    check()  # healthy: no error
    check_physics(data, check.baseline)
    getattr(data, array)[index] = bad
    with pytest.raises(PhysicsError, match="non-finite state at t=0.000 s"):
        check()
    with pytest.raises(PhysicsError, match="non-finite"):
        check_physics(data, check.baseline)


def test_a_fatal_warning_since_the_baseline_is_named(data):
    check = PhysicsCheck(data)
    data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number += 1
    with pytest.raises(PhysicsError, match="mjWARN_BADQACC"):
        check()
    check.rebase()  # counted from now on: the old warning is forgiven
    check()
    data.warning[mujoco.mjtWarning.mjWARN_CONTACTFULL].number += 2
    with pytest.raises(PhysicsError, match="mjWARN_CONTACTFULL"):
        check_physics(data, check.baseline)
    assert warning_counts(data).sum() == 3


def test_a_harmless_warning_is_not_an_error(data):
    check = PhysicsCheck(data)
    data.warning[mujoco.mjtWarning.mjWARN_INERTIA].number += 1  # not fatal
    check()
