"""Property tests of the envs' action check: anything but two finite real numbers is an
ActionError (a ValueError) before the simulation moves; every real pair drives the motors with
the clipped, scaled command. One env of each kind serves every example."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from slamgym import constants as C
from slamgym.envs.actions import ActionError
from slamgym.envs.navigate import NavigateEnv
from slamgym.envs.sim import wheel_commands
from slamgym.envs.slam_env import SlamEnv


@pytest.fixture(scope="module")
def slam_env():
    env = SlamEnv("Static", laps=0.05, profile="ideal")
    env.reset(seed=0)
    yield env
    env.close()


@pytest.fixture(scope="module")
def navigate_env():
    env = NavigateEnv("Static", profile="ideal")
    env.reset(seed=0)
    yield env
    env.close()


REAL_DTYPES = st.sampled_from(
    [np.bool_, np.int8, np.int32, np.int64, np.uint8, np.uint64, np.float16, np.float32, np.float64]
)
FLOATS = st.sampled_from([np.float16, np.float32, np.float64])
NON_FINITE = st.sampled_from([np.nan, np.inf, -np.inf])
BAD_SHAPES = st.sampled_from([(), (0,), (1,), (3,), (4,), (2, 1), (1, 2), (2, 2), (1, 1, 2)])

BAD_ACTIONS = st.one_of(
    # a wrong shape, any dtype a Box would take
    st.tuples(REAL_DTYPES, BAD_SHAPES).flatmap(
        lambda d: hnp.arrays(d[0], d[1], elements=st.just(0) if d[0] is np.bool_ else None)
    ),
    # NaN or inf in either slot, of any float width, as an array or a list
    st.tuples(FLOATS, NON_FINITE, st.floats(-2, 2), st.booleans(), st.booleans()).map(
        lambda t: (
            (np.array([t[1], t[2]] if t[3] else [t[2], t[1]], dtype=t[0]))
            if t[4]
            else ([t[1], t[2]] if t[3] else [t[2], t[1]])
        )
    ),
    # not real numbers: complex, strings (even numeric ones), objects, ragged or nested lists
    hnp.arrays(np.complex128, 2),
    st.lists(st.sampled_from(["1", "0.5", "abc", ""]), min_size=2, max_size=2),
    st.sampled_from(
        [
            None,
            "0.5 0.1",
            {"v": 0.5, "w": 0.0},
            [None, 0.0],
            [0.0, None],
            [object(), 1.0],
            [[0.1, 0.2], 0.3],
            [10**400, 0.0],
            [1 + 2j, 0.0],
            np.array([0.1, 0.2], dtype=object),
            [0.1, "0.2"],
        ]
    ),
    st.lists(st.floats(-1, 1), min_size=3, max_size=5),
    st.lists(st.floats(-1, 1), max_size=1),
)


def _refused(env, action) -> None:
    t, qpos, ctrl = env.sim.data.time, env.sim.data.qpos.copy(), env.sim.data.ctrl.copy()
    with pytest.raises(ActionError, match="action") as info:
        env.step(action)
    assert isinstance(info.value, ValueError)
    assert "expected" in str(info.value)
    # nothing moved: not the clock, the state or the motor command
    assert env.sim.data.time == t
    assert np.array_equal(env.sim.data.qpos, qpos) and np.array_equal(env.sim.data.ctrl, ctrl)


@settings(max_examples=80)
@given(BAD_ACTIONS)
def test_slam_env_refuses_bad_actions_before_stepping(slam_env, action):
    _refused(slam_env, action)


@settings(max_examples=80)
@given(BAD_ACTIONS)
def test_navigate_env_refuses_bad_actions_before_stepping(navigate_env, action):
    _refused(navigate_env, action)


GOOD_ACTIONS = st.one_of(
    st.tuples(REAL_DTYPES, st.integers(-3, 3), st.integers(-3, 3)).map(
        lambda t: np.array([t[1], t[2]]).astype(t[0])
    ),
    st.tuples(FLOATS, st.floats(-3, 3), st.floats(-3, 3)).map(
        lambda t: np.array([t[1], t[2]], dtype=t[0])
    ),
    st.lists(st.one_of(st.floats(-1e30, 1e30), st.integers(-5, 5)), min_size=2, max_size=2),
    st.tuples(st.floats(-3, 3), st.floats(-3, 3)),
)


def _expected_ctrl(env, a0: float, a1: float, scale: tuple[float, float], limit: float = 1.0):
    v = min(max(a0, -limit), limit) * scale[0]
    w = min(max(a1, -limit), limit) * scale[1]
    return np.array(wheel_commands(v, w))


def _as_floats(action) -> tuple[float, float]:
    a = np.asarray(action)
    return float(a[0]), float(a[1])


@settings(max_examples=15)
@given(GOOD_ACTIONS)
def test_slam_env_drives_the_clipped_command(slam_env, action):
    obs, _, terminated, truncated, _ = slam_env.step(action)
    a0, a1 = _as_floats(action)
    v = float(np.clip(a0, -C.MAX_LINEAR_SPEED, C.MAX_LINEAR_SPEED))
    w = float(np.clip(a1, -C.MAX_ANGULAR_SPEED, C.MAX_ANGULAR_SPEED))
    np.testing.assert_allclose(
        slam_env.sim.data.ctrl[slam_env.sim.motors], wheel_commands(v, w), rtol=1e-6
    )
    assert slam_env.observation_space.contains(obs)
    if terminated or truncated:
        slam_env.reset(seed=1)


@settings(max_examples=40)
@given(GOOD_ACTIONS)
def test_navigate_env_drives_the_clipped_scaled_command(navigate_env, action):
    obs, _, terminated, truncated, _ = navigate_env.step(action)
    a0, a1 = _as_floats(action)
    expected = _expected_ctrl(navigate_env, a0, a1, navigate_env._speed)
    np.testing.assert_allclose(
        navigate_env.sim.data.ctrl[navigate_env.sim.motors], expected, rtol=1e-12
    )
    assert obs.shape == (365,) and np.isfinite(obs).all()
    if terminated or truncated:
        navigate_env.reset(seed=1)
