"""NavigateEnv: API checks on every navigation id, free-space tasks, scan, collisions, goals."""

import math
from unittest.mock import patch

import gymnasium as gym
import mujoco
import numpy as np
import pytest
from stable_baselines3.common.env_checker import check_env

from slamgym.envs.navigate import SCAN_RINGS_DEG, SPAWN_MARGIN, NavigateEnv
from slamgym.envs.registration import navigation_env_ids
from slamgym.envs.route_geometry import point_polygon_distance, static_footprints
from slamgym.sensors.laser_scan import FAR_MARGIN
from slamgym.sensors.raycast import mujoco_cast
from slamgym.transforms import yaw_quat


@pytest.mark.parametrize("env_id", navigation_env_ids())
def test_sb3_check_env(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped, warn=True)
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    assert not info["collision"]
    env.close()


def test_scenario_keyword_and_ids_agree():
    a = gym.make("slamgym/Navigate-v0", scenario="ramp15").unwrapped
    b = gym.make("slamgym/NavigateRamp15-v0").unwrapped
    assert a.sim.scenario.name == b.sim.scenario.name == "Ramp15"
    oa, _ = a.reset(seed=7)
    ob, _ = b.reset(seed=7)
    np.testing.assert_array_equal(oa, ob)  # same seed, same task, same noise


@pytest.mark.parametrize("scenario", ["Static", "Ramp30", "SymmetricCorridor"])
def test_starts_and_goals_are_in_free_space(scenario):
    env = NavigateEnv(scenario)
    footprints = static_footprints(env.sim.model)
    need = env.robot_radius + SPAWN_MARGIN - env.free_space.resolution  # grid quantisation
    for seed in range(15):
        _, info = env.reset(seed=seed)
        T = info["ground_truth"]["pose"]
        centre = T[:2, :2] @ env.robot_centre + T[:2, 3]
        for point in (centre, info["goal"]):
            gap = min(float(point_polygon_distance(point, fp.polygon)[0]) for fp in footprints)
            assert gap >= need, (seed, point, gap)
        lo, hi = env.goal_distance
        assert lo - 1e-9 <= info["goal_distance_m"] <= hi + 0.05  # settling moves the base mm


def test_scan_matches_mujoco_rays():
    env = NavigateEnv("Static", scan_noise_std=0.0)
    obs, info = env.reset(seed=11)
    T = info["ground_truth"]["pose"] @ env.sim.extrinsics["lidar"]
    origin = T[:3, 3]
    expected = np.full(360, np.inf)
    for elev in np.radians(SCAN_RINGS_DEG):
        az = np.radians(np.arange(360.0))
        local = np.stack([np.cos(elev) * np.cos(az), np.cos(elev) * np.sin(az)], 1)
        dirs = np.column_stack([local, np.full(360, np.sin(elev))]) @ T[:3, :3].T
        t = mujoco_cast(env.sim.model, env.sim.data, origin, dirs, groups=(0,))
        z = origin[2] + t * dirs[:, 2]
        ok = (t >= 0.9) & (z >= 0.05) & (z <= 1.3)
        expected = np.minimum(expected, np.where(ok, t * np.hypot(dirs[:, 0], dirs[:, 1]), np.inf))
    expected = np.minimum(expected, env.scan_range) / env.scan_range
    assert (expected < 1).sum() > 30  # the pose sees obstacles, so the check has teeth
    np.testing.assert_allclose(obs[:360], expected, atol=2e-4)


def _free_cell_facing_east(env):
    """The free cell farthest east and the yaw 0 pose there: a wall or obstacle lies ahead."""
    cells = env.free_cells
    x, y = cells[np.argmax(cells[:, 0] + 1e-3 * cells[:, 1])]
    return x - env.robot_centre[0], y  # base_link ahead of the robot's centre


def test_driving_into_an_obstacle_is_a_collision():
    env = NavigateEnv("Static", max_steps=200)
    x, y = _free_cell_facing_east(env)
    env.reset(seed=0, options={"start_pose": (x, y, 0.0), "goal": (x - 5.0, y)})
    total, steps = 0.0, 0
    while True:
        _, r, term, trunc, info = env.step(np.array([1.0, 0.0]))
        total += r
        steps += 1
        if term or trunc:
            break
    assert term and info["collision"] and not info["is_success"]
    m = env.sim.model
    names = {m.geom(g).name for g in range(m.ngeom) if m.geom_group[g] == 0}
    assert info["collision_with"] in names or info["collision_with"].startswith("geom")
    assert r < -env.weights[3] + 0.2  # the last step carries the collision penalty
    assert info["path_length_m"] < env.robot_radius + SPAWN_MARGIN + 0.5


def test_reaching_the_goal_terminates_with_success():
    env = NavigateEnv("Static", scan_noise_std=0.0)
    cells = env.free_cells
    fs = env.free_space
    # a straight free run of 3 m along +x
    for cx, cy in cells[::97]:
        x = cx - env.robot_centre[0]
        if all(
            fs.is_free((x + d, cy)) and fs.is_free((cx + d, cy)) for d in np.arange(0, 3.1, 0.1)
        ):
            break
    else:
        pytest.fail("no straight 3 m run in free space")
    obs, info = env.reset(seed=0, options={"start_pose": (x, cy, 0.0), "goal": (x + 2.0, cy)})
    assert obs[360] * env.scan_range == pytest.approx(2.0, abs=0.01)
    assert obs[361] == pytest.approx(1.0, abs=1e-3)  # straight ahead
    total = 0.0
    for _ in range(100):
        obs, r, term, trunc, info = env.step(np.array([0.5, 0.0]))
        total += r
        if term or trunc:
            break
    assert term and info["is_success"] and not info["collision"]
    # progress (~1.5 m to within 0.5 m) + goal bonus - time
    assert total == pytest.approx(1.5 + 10.0 - 0.01 * env.steps, abs=0.1)
    assert 1.4 < info["path_length_m"] < 1.7
    assert obs[363] == pytest.approx(0.5, abs=0.1)  # encoder speed / max speed


def test_slam_pose_source_uses_the_wheel_estimate():
    env = NavigateEnv("Static", pose_source="slam", frontend="wheel")
    obs, info = env.reset(seed=5)
    np.testing.assert_allclose(info["pose_estimate"], info["ground_truth"]["pose"], atol=1e-9)
    for _ in range(40):
        obs, _, term, trunc, info = env.step(np.array([0.3, 0.6]))
        if term or trunc:
            break
    est, gt = info["pose_estimate"], info["ground_truth"]["pose"]
    err = float(np.linalg.norm(est[:2, 3] - gt[:2, 3]))
    assert 1e-4 < err < 0.5  # odometry drifts a little from the truth
    rel = est[:2, :2].T @ (info["goal"] - est[:2, 3])
    assert obs[360] * env.scan_range == pytest.approx(np.hypot(*rel), rel=1e-5)
    assert math.atan2(obs[362], obs[361]) == pytest.approx(math.atan2(rel[1], rel[0]), abs=1e-5)


def test_pedestrian_contact_is_a_collision():
    env = NavigateEnv("Dynamic", variation="none")
    xy, _ = env.sim.pedestrians.poses(0.0)  # where reset puts the people (the fixed walks)
    person = xy[0]
    env.reset(seed=0, options={"start_pose": (person[0] + 0.3, person[1], 0.0)})
    _, _, term, _, info = env.step(np.zeros(2))
    assert term and info["collision_with"] == "pedestrian_0"


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"goal_distance": (5.0, 2.0)}, "goal_distance"),
        ({"pose_source": "odometry"}, "pose_source"),
        ({"max_linear_speed": 3.0}, "max_linear_speed"),
        ({"scan_rings_deg": (-20.0,)}, "scan_rings_deg"),
        ({"max_steps": 0}, "max_steps"),
        ({"scenario": "Moon"}, "unknown scenario"),
    ],
)
def test_bad_arguments_are_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        NavigateEnv(**kwargs)


def test_bad_action_is_refused():
    env = NavigateEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.array([np.nan, 0.0]))


def test_pedestrian_ray_culling_keeps_every_hit():
    """The scan casts at people only the rays that can see them: every ray that hits a person
    within range is among them, and the scan equals the one with every ray cast at the people
    (noise on, the same draws)."""
    env = NavigateEnv("Dynamic", variation="none")  # the fixed walks: known before reset
    caster = env.scan.dynamic
    every_ray = np.arange(len(env.scan.directions))
    rng = np.random.default_rng(4)
    hits = kept = total = 0
    for seed in range(3):
        xy, _ = env.sim.pedestrians.poses(0.0)  # start 2.5 m from a person: they are in view
        x, y = xy[seed] + 2.5 * np.array([math.cos(seed), math.sin(seed)])
        env.reset(seed=seed, options={"start_pose": (x, y, float(seed))})
        for _ in range(40):
            _, _, term, trunc, info = env.step(rng.uniform(-1, 1, 2))
            pose = info["ground_truth"]["pose"]
            T = pose @ env.sim.extrinsics["lidar"]
            origin, R = T[:3, 3], T[:3, :3]
            dirs = env.scan.directions @ R.T
            every = caster.cast(env.sim.data, origin, dirs, 3.0 * env.scan_range)
            cast, cast_dirs = env.scan.people_rays(env.sim.data, origin, R, dirs)
            np.testing.assert_array_equal(cast_dirs, dirs[cast])
            horizontal = every * np.hypot(dirs[:, 0], dirs[:, 1])
            hit = np.flatnonzero(horizontal <= env.scan_range + FAR_MARGIN)
            assert np.isin(hit, cast).all(), (seed, np.setdiff1d(hit, cast))
            state = env.np_random.bit_generator.state
            scan = env.scan
            culled = scan.cast(env.sim.data, pose, env.np_random).copy()  # a reused buffer
            env.np_random.bit_generator.state = state
            cast_all = lambda d, o, R, dirs: (every_ray, dirs)  # noqa: E731
            with patch.object(scan, "people_rays", cast_all):
                np.testing.assert_array_equal(culled, scan.cast(env.sim.data, pose, env.np_random))
            hits, kept, total = hits + len(hit), kept + len(cast), total + len(dirs)
            if term or trunc:
                break
    assert hits > 200  # people were seen, so the check has teeth
    assert kept < 0.1 * total  # and most rays were not cast at them
    # the sensor inside a person's bound: every ray is cast
    centre = env.sim.data.geom_xpos[caster.geom_ids[0]]
    everywhere, _ = env.scan.people_rays(env.sim.data, centre, np.eye(3), env.scan.directions)
    np.testing.assert_array_equal(everywhere, every_ray)
    # from where everybody is out of range, no ray is cast at the people
    people = env.sim.data.mocap_pos[:, :2]
    cells = env.free_cells
    gap = np.min(np.linalg.norm(cells[:, None] - people[None], axis=2), axis=1)
    assert gap.max() > env.scan_range + FAR_MARGIN + 0.5  # the hall has such a place
    away = np.array([*cells[np.argmax(gap)], centre[2]])
    assert len(env.scan.people_rays(env.sim.data, away, np.eye(3), env.scan.directions)[0]) == 0


def test_people_stand_where_their_loops_put_them_at_the_step_end():
    """step() places the people before the physics at the step's end time: after it, their
    bodies and geoms (what the scan casts and the collision test reads) are there."""
    env = NavigateEnv("Dynamic")
    env.reset(seed=2)
    d, ped = env.sim.data, env.sim.pedestrians
    for _ in range(3):
        _, _, _, _, info = env.step(np.array([0.5, 0.2]))
        xy, yaw = ped.poses(info["time"])
        ids = env.sim.ped_mocap_ids
        np.testing.assert_array_equal(d.mocap_pos[ids, :2], xy)
        body = [int(np.flatnonzero(env.sim.model.body_mocapid == i)[0]) for i in ids]
        np.testing.assert_allclose(d.xpos[body, :2], xy, atol=1e-12)  # kinematics ran after
        heading = np.arctan2(d.xmat[body, 3], d.xmat[body, 0])
        np.testing.assert_allclose(heading, yaw, atol=1e-9)


def test_pedestrian_poses_follow_the_loops():
    """Pedestrians.poses and .place against a direct numpy evaluation."""
    ped = NavigateEnv("Dynamic").sim.pedestrians
    for t in np.linspace(0.0, 500.0, 97):
        xy, yaw = ped.poses(float(t))
        for i, loop in enumerate(ped.loops):
            pts = np.asarray(loop.waypoints, dtype=float)
            seg = np.roll(pts, -1, axis=0) - pts
            cum = np.concatenate(([0.0], np.cumsum(np.linalg.norm(seg, axis=1))))
            s = (loop.phase_m + loop.speed * t) % cum[-1]
            k = int(np.searchsorted(cum, s, side="right") - 1)
            expected = pts[k] + seg[k] * ((s - cum[k]) / (cum[k + 1] - cum[k]))
            np.testing.assert_allclose(xy[i], expected, atol=1e-12)
            assert yaw[i] == pytest.approx(math.atan2(seg[k, 1], seg[k, 0]), abs=1e-12)
        # what SlamEnv writes into the mocap bodies: the same values, in the given rows
        pos, q = np.full((5, 3), 7.0), np.full((5, 4), 7.0)
        rows = np.array([3, 0, 4])
        ped.place(float(t), pos, q, rows)
        np.testing.assert_array_equal(pos[rows, :2], xy)
        np.testing.assert_array_equal(q[rows], [yaw_quat(a) for a in yaw])
        assert (pos[rows, 2] == 7.0).all() and (pos[[1, 2]] == 7.0).all()  # nothing else


def test_light_step_skips_the_sensors_and_not_the_physics():
    """The light step turns MuJoCo's sensors and constraint islands off (nothing reads the
    sensors; one robot is one island) and back on for SlamEnv's reset; the trajectory is the
    same bit for bit as with them on."""
    light, sensing = NavigateEnv("Static"), NavigateEnv("Static")
    sensing._flags_light = sensing._flags_sensing  # as if the step read the sensors
    for env in (light, sensing):
        env.reset(seed=3)
    assert light.sim.model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_SENSOR
    assert light.sim.model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_ISLAND
    assert np.linalg.norm(light.sim.data.sensordata[light.sim.quat]) == pytest.approx(1.0)
    rng = np.random.default_rng(0)
    for a in rng.uniform(-1, 1, (30, 2)):
        obs_l, *_ = light.step(a)
        obs_s, *_ = sensing.step(a)
        np.testing.assert_array_equal(obs_l, obs_s)
    np.testing.assert_array_equal(light.sim.data.qpos, sensing.sim.data.qpos)
    np.testing.assert_array_equal(light.sim.data.qvel, sensing.sim.data.qvel)
