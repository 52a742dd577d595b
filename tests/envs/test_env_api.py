"""Every registered scenario gets every API check (docs/design.md's interface contract)."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env

from slamgym.envs.scenarios import SCENARIOS
from slamgym.physics import PhysicsError


def make(name, **kw):
    return gym.make(f"slamgym/{name}-v0", **kw)


def test_ids_are_registered():
    for name in SCENARIOS:
        assert f"slamgym/{name}-v0" in gym.registry
        assert gym.registry[f"slamgym/{name}-v0"].max_episode_steps > 0


def test_gymnasium_check_env(scenario):
    env = make(scenario)
    gym_check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_sb3_check_env(scenario):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = make(scenario)
    with pytest.warns(UserWarning):  # SB3 warns about the large non-image Box; that's fine
        sb3_check_env(env.unwrapped, warn=True)
    env.close()


def test_spaces_and_shapes(scenario):
    env = make(scenario)
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(np.array([0.5, 0.0], np.float32))
    assert obs["lidar"].shape == (16, 1800) and obs["lidar"].dtype == np.float32
    assert obs["imu"].shape == (20, 10) and obs["imu"].dtype == np.float32
    assert obs["wheels"].shape == (2,) and obs["wheels"].dtype == np.float64
    assert "camera" not in obs
    assert info["time"] == pytest.approx(0.1)
    gt = info["ground_truth"]
    assert gt["pose"].shape == (4, 4) and gt["linear_velocity"].shape == (3,)
    assert np.allclose(gt["pose"][:3, :3] @ gt["pose"][:3, :3].T, np.eye(3), atol=1e-9)
    assert set(env.unwrapped.extrinsics) == {"lidar", "imu", "camera"}
    assert env.observation_space.contains(obs)
    env.close()


def test_reset_places_robot_at_route_start(scenario):
    """On route[0] facing route[1] for the fixed run; within the seeded band's decimetres and
    degrees of it otherwise (tests/envs/test_variation.py checks the band)."""
    for variation, dist, cos in (("none", 0.02, 0.999), ("seeded", 0.4, 0.998)):
        env = make(scenario, variation=variation)
        _, info = env.reset(seed=0)
        route = env.unwrapped.route
        T = info["ground_truth"]["pose"]
        assert np.linalg.norm(T[:2, 3] - np.asarray(route[0])) < dist
        heading = np.asarray(route[1]) - np.asarray(route[0])
        assert np.dot(T[:2, 0], heading / np.linalg.norm(heading)) > cos
        env.close()


def test_same_seed_reproduces_bit_for_bit():
    def run(seed):
        env = make("Dynamic")
        obs, _ = env.reset(seed=seed)
        out = []
        for k in range(8):
            obs, *_, info = env.step(np.array([0.6, 0.3 * np.sin(k)], np.float32))
            out.append(
                (
                    obs["lidar"].copy(),
                    obs["imu"].copy(),
                    obs["wheels"].copy(),
                    info["ground_truth"]["pose"].copy(),
                )
            )
        env.close()
        return out

    a, b, c = run(7), run(7), run(8)
    for x, y in zip(a, b):
        for u, v in zip(x, y):
            assert np.array_equal(u, v)
    assert not np.array_equal(a[-1][0], c[-1][0])  # another seed: other noise


@pytest.mark.parametrize(
    "action, match",
    [
        (np.array([np.nan, 0.0]), "not finite"),
        (np.array([0.0, np.inf]), "not finite"),
        (np.zeros(3), "shape"),
        (np.zeros((2, 1)), "shape"),
    ],
)
def test_bad_actions_raise_before_stepping(action, match):
    env = make("Static")
    env.reset(seed=0)
    t = env.unwrapped.data.time
    with pytest.raises(ValueError, match=match):
        env.unwrapped.step(action)
    assert env.unwrapped.data.time == t
    env.close()


def test_step_before_reset_raises():
    env = make("Static").unwrapped
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2, np.float32))
    env.close()


def test_divergence_raises_physics_error_not_reset():
    env = make("Static")
    env.reset(seed=0)
    env.unwrapped.data.qvel[0] = 1e12  # MuJoCo flags velocities beyond 1e10 as diverged
    with pytest.raises(PhysicsError, match="BADQVEL|non-finite"):
        env.unwrapped.step(np.zeros(2, np.float32))
    env.close()


def test_bad_constructor_arguments():
    with pytest.raises(ValueError, match="laps"):
        make("Static", laps=-1)
    with pytest.raises(ValueError, match="Nowhere"):
        gym.make("slamgym/Static-v0", scenario="Nowhere")


def test_ground_truth_never_jumps(scenario):
    from slamgym.agents import RouteFollower

    env = make(scenario)
    obs, info = env.reset(seed=3)
    follower = RouteFollower(env.unwrapped)
    prev = info["ground_truth"]["pose"][:3, 3].copy()
    for _ in range(100):  # 10 s
        obs, _, term, trunc, info = env.step(follower.act(obs, info))
        p = info["ground_truth"]["pose"][:3, 3]
        # 0.1 s at <= 1.5 m/s: never more than 0.15 m (plus a margin for contact settling)
        assert np.linalg.norm(p - prev) < 0.2
        prev = p.copy()
    env.close()
