"""The spinning VLP-16: geometry, no self-hits, motion distortion, noise, moving people, config."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import numpy as np
import pytest

from slamgym.constants import BASE_BODY, LIDAR_COLUMNS, LIDAR_RINGS, SUBSTEPS
from slamgym.sensors.lidar import LidarConfig, Vlp16, interpolate_poses
from slamgym.sensors.raycast import mujoco_cast

ASSETS = Path(__file__).resolve().parents[2] / "assets"
TOL = 1e-3  # m
DT = 0.1 / SUBSTEPS

# Box room around the robot (base_link at the origin, LiDAR 0.12 m ahead of it at z = 0.96):
# inner wall faces at x = -6 and +8, y = -5 and +4, floor z = 0, walls 5 m high, open top.
ROOM_PLANES = [  # (axis, coordinate): the faces a ray can leave the room through
    (0, 8.0),
    (0, -6.0),
    (1, 4.0),
    (1, -5.0),
    (2, 0.0),
]
ROOM = """
<geom name="floor" class="static" type="plane" size="0 0 1"/>
<geom name="wall_east" class="static" type="box" size="0.1 10 3" pos="8.1 0 2"/>
<geom name="wall_west" class="static" type="box" size="0.1 10 3" pos="-6.1 0 2"/>
<geom name="wall_north" class="static" type="box" size="10 0.1 3" pos="0 4.1 2"/>
<geom name="wall_south" class="static" type="box" size="10 0.1 3" pos="0 -5.1 2"/>
"""


def _scene(tmp_path: Path, world: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """A scene file that includes the real common.xml and robot.xml, plus ``world``."""
    xml = f"""<mujoco model="lidar_test">
  <include file="{ASSETS / "common.xml"}"/>
  <include file="{ASSETS / "robot.xml"}"/>
  <worldbody>{world}</worldbody>
</mujoco>"""
    path = tmp_path / "scene.xml"
    path.write_text(xml)
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def _base_pose(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, BASE_BODY)
    T = np.eye(4)
    T[:3, :3] = data.xmat[body].reshape(3, 3)
    T[:3, 3] = data.xpos[body]
    return T


def _rz(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _turning_poses(T0: np.ndarray, omega: float, times: np.ndarray) -> np.ndarray:
    """world<-base_link turning in place about base_link's z at omega (rad/s)."""
    T = np.repeat(T0[None], len(times), axis=0)
    T[:, :3, :3] = np.stack([_rz(omega * t) for t in times]) @ T0[:3, :3]
    return T


def _room_ranges(origins: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Analytic first hit inside the convex room: the nearest exit plane along each ray."""
    best = np.full(dirs.shape[:-1], np.inf)
    for axis, coord in ROOM_PLANES:
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (coord - origins[..., axis]) / dirs[..., axis]
        best = np.where((t > 0) & (t < best), t, best)
    return best


def _world_rays(lidar: Vlp16, sensor_poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(origins, directions) (rings, columns, 3) in the world, from per-column sensor poses."""
    dirs = np.einsum("cij,rcj->rci", sensor_poses[:, :3, :3], lidar.directions)
    origins = np.broadcast_to(sensor_poses[None, :, :3, 3], dirs.shape)
    return origins, dirs


def _room_surface_distance(points: np.ndarray) -> np.ndarray:
    return np.min([np.abs(points[:, axis] - coord) for axis, coord in ROOM_PLANES], axis=0)


@pytest.fixture
def room(tmp_path):
    return _scene(tmp_path, ROOM)


def _exact(model, data, **kw) -> Vlp16:
    return Vlp16(model, data, LidarConfig(range_noise_std=0.0, **kw))


# ------------------------------------------------------------------------------ geometry
def test_box_room_matches_analytic_ranges(room):
    model, data = room
    lidar = _exact(model, data)
    np.testing.assert_allclose(lidar.extrinsic[:3, 3], [0.12, 0.0, 0.8])
    T0 = _base_pose(model, data)
    poses = np.repeat(T0[None], SUBSTEPS + 1, axis=0)
    ranges = lidar.end_scan(poses)
    assert ranges.shape == (LIDAR_RINGS, LIDAR_COLUMNS) and ranges.dtype == np.float32

    sensor = T0 @ lidar.extrinsic
    origins, dirs = _world_rays(lidar, np.repeat(sensor[None], LIDAR_COLUMNS, axis=0))
    expected = _room_ranges(origins, dirs)
    assert np.isfinite(expected).all() and (ranges > 0).all()
    np.testing.assert_allclose(ranges, expected, atol=TOL)

    # the -15 deg ring sees only floor: range = height / sin(15 deg)
    h = sensor[2, 3]
    np.testing.assert_allclose(h, 0.96, atol=1e-9)
    np.testing.assert_allclose(ranges[0], h / np.sin(np.deg2rad(15.0)), atol=TOL)
    # azimuth convention: column 0 rear, 450 left, 900 front, 1350 right (ring 8 = +1 deg)
    c1 = np.cos(np.deg2rad(1.0))
    np.testing.assert_allclose(
        ranges[8, [0, 450, 900, 1350]],
        np.array([6.0 + 0.12, 4.0, 8.0 - 0.12, 5.0]) / c1,
        atol=TOL,
    )


def test_no_self_hits_and_sky_is_zero(tmp_path):
    # far walls only (no floor, no ceiling); they reach 2 m up and 5 m down
    walls = "".join(
        f'<geom class="static" type="box" size="{sx} {sy} 3.5" pos="{x} {y} -1.5"/>'
        for sx, sy, x, y in [(0.2, 11, 10.2, 0), (0.2, 11, -10.2, 0), (11, 0.2, 0, 10.2),
                             (11, 0.2, 0, -10.2)]
    )  # fmt: skip
    model, data = _scene(tmp_path, walls)
    lidar = _exact(model, data)
    T0 = _base_pose(model, data)
    ranges = lidar.end_scan(np.repeat(T0[None], SUBSTEPS + 1, axis=0))

    # without the group filter the rays would hit the robot (the LiDAR sits inside its housing)
    origin = (T0 @ lidar.extrinsic)[:3, 3]
    geomid = np.empty(1, np.int32)
    d_all = mujoco.mj_ray(model, data, origin, np.array([1.0, 0, 0]), None, 1, -1, geomid)
    assert 0 <= d_all < 0.2

    returns = ranges > 0
    assert returns.mean() > 0.3 and (~returns).mean() > 0.2
    nearest_wall = 10.0 - 0.12
    assert ranges[returns].min() >= nearest_wall - TOL
    assert (ranges[15] == 0.0).all()  # +15 deg clears the 2 m walls everywhere: sky
    sky = ~returns
    assert (ranges[sky] == 0.0).all()
    points, times, rings = lidar.points(ranges)
    assert len(points) == returns.sum() == len(times) == len(rings)
    assert np.linalg.norm(points, axis=1).min() >= nearest_wall - TOL
    assert not (rings == 15).any()


# ------------------------------------------------------------------------------ motion
def test_motion_distortion_turning_in_place(room):
    model, data = room
    lidar = _exact(model, data)
    T0 = _base_pose(model, data)
    omega = 1.0  # rad/s, counter-clockwise seen from above
    boundaries = np.arange(SUBSTEPS + 1) * DT
    standing = lidar.end_scan(np.repeat(T0[None], SUBSTEPS + 1, axis=0))
    turning = lidar.end_scan(_turning_poses(T0, omega, boundaries))

    # each column was cast from the exact pose at its firing time (computed here independently)
    truth = _turning_poses(T0, omega, lidar.column_times) @ lidar.extrinsic
    origins, dirs = _world_rays(lidar, truth)
    np.testing.assert_allclose(turning, _room_ranges(origins, dirs), atol=TOL)
    np.testing.assert_allclose(turning[:, 0], standing[:, 0], atol=TOL)  # same pose at t = 0
    late = lidar.column_times > 0.09
    assert np.abs(turning - standing)[:, late].max() > 0.1

    # de-rotating each column by its firing pose recovers the room within a few mm ...
    pts, times, rings = lidar.points(turning)
    cols = np.rint(times / (0.1 / LIDAR_COLUMNS)).astype(int)
    world = np.einsum("nij,nj->ni", truth[cols, :3, :3], pts) + truth[cols, :3, 3]
    assert _room_surface_distance(world).max() < 3e-3
    # ... while taking the whole scan at the start pose displaces the late columns by about
    # r * omega * t (r: distance from the rotation axis)
    start = T0 @ lidar.extrinsic
    naive = pts @ start[:3, :3].T + start[:3, 3]
    shift = np.linalg.norm(world - naive, axis=1)
    r_axis = np.linalg.norm((world - T0[:3, 3])[:, :2], axis=1)
    sel = times > 0.09
    ratio = shift[sel] / (r_axis[sel] * omega * times[sel])
    np.testing.assert_allclose(np.median(ratio), 1.0, atol=0.02)
    assert np.median(shift[sel]) > 0.3
    assert np.median(_room_surface_distance(naive[sel])) > 0.05


def test_driving_an_arc_casts_each_column_from_its_own_pose(room):
    model, data = room
    lidar = _exact(model, data)
    T0 = _base_pose(model, data)
    v, omega = 1.5, 1.0  # m/s, rad/s: the action bounds

    def arc(times: np.ndarray) -> np.ndarray:
        T = _turning_poses(T0, omega, times)
        T[:, 0, 3] += v / omega * np.sin(omega * times)
        T[:, 1, 3] += v / omega * (1.0 - np.cos(omega * times))
        return T

    ranges = lidar.end_scan(arc(np.arange(SUBSTEPS + 1) * DT))
    # truth on the exact arc; the substep chords deviate from it by < 0.01 mm
    origins, dirs = _world_rays(lidar, arc(lidar.column_times) @ lidar.extrinsic)
    np.testing.assert_allclose(ranges, _room_ranges(origins, dirs), atol=TOL)


def test_pose_interpolation_is_linear_and_geodesic():
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(0)
    Ra = Rotation.random(5, random_state=1)
    rel = rng.normal(size=(5, 3)) * 0.3
    T_a = np.tile(np.eye(4), (5, 1, 1))
    T_b = T_a.copy()
    T_a[:, :3, :3] = Ra.as_matrix()
    T_b[:, :3, :3] = (Ra * Rotation.from_rotvec(rel)).as_matrix()
    T_a[:, :3, 3] = rng.normal(size=(5, 3))
    T_b[:, :3, 3] = rng.normal(size=(5, 3))
    idx = np.repeat(np.arange(5), 7)
    f = np.tile(np.linspace(0, 1, 7), 5)
    R, p = interpolate_poses(T_a, T_b, idx, f)
    expected = (Ra[idx] * Rotation.from_rotvec(rel[idx] * f[:, None])).as_matrix()
    np.testing.assert_allclose(R, expected, atol=1e-12)
    np.testing.assert_allclose(p, T_a[idx, :3, 3] * (1 - f[:, None]) + T_b[idx, :3, 3] * f[:, None])


# ------------------------------------------------------------------------------ noise, limits
def test_noise_std_and_reproducibility(room):
    model, data = room
    T0 = _base_pose(model, data)
    poses = np.repeat(T0[None], SUBSTEPS + 1, axis=0)
    truth = _exact(model, data).end_scan(poses)
    for std in (0.02, 0.05):
        lidar = Vlp16(model, data, LidarConfig(range_noise_std=std))
        a = lidar.end_scan(poses, np.random.default_rng(42))
        b = lidar.end_scan(poses, np.random.default_rng(42))
        c = lidar.end_scan(poses, np.random.default_rng(43))
        assert np.array_equal(a, b)
        assert not np.array_equal(a, c)
        ret = (a > 0) & (truth > 0)
        assert ret.mean() > 0.99
        err = (a - truth)[ret].astype(np.float64)
        assert abs(err.std() / std - 1.0) < 0.1
        assert abs(err.mean()) < 5 * std / np.sqrt(err.size)
    with pytest.raises(TypeError, match="rng"):
        lidar.end_scan(poses)


def test_range_limits_intensity_and_points(room):
    model, data = room
    T0 = _base_pose(model, data)
    poses = np.repeat(T0[None], SUBSTEPS + 1, axis=0)
    full = _exact(model, data).end_scan(poses)
    clipped = _exact(model, data, min_range=4.0, max_range=6.0).end_scan(poses)
    inside = (full >= 4.0) & (full <= 6.0)
    assert 0.1 < inside.mean() < 0.9
    np.testing.assert_array_equal(clipped[inside], full[inside])
    assert (clipped[~inside] == 0.0).all()

    lidar = _exact(model, data, max_range=6.0)
    intensity = lidar.intensity(clipped)
    assert intensity.dtype == np.float32
    np.testing.assert_allclose(intensity[inside], 255.0 * (1 - clipped[inside] / 6.0), rtol=1e-5)
    assert (intensity[~inside] == 0).all()

    points, times, rings = lidar.points(clipped)
    assert points.shape == (inside.sum(), 3) and points.dtype == np.float64
    np.testing.assert_allclose(np.linalg.norm(points, axis=1), clipped[inside], rtol=1e-6)
    rr, cc = np.nonzero(inside)
    np.testing.assert_array_equal(rings, rr)
    np.testing.assert_allclose(times, cc * (0.1 / LIDAR_COLUMNS))
    assert times.max() < 0.1
    with pytest.raises(ValueError, match="shape"):
        lidar.points(clipped[:, :10])


# ------------------------------------------------------------------------------ moving people
PEOPLE = "".join(
    f'<body name="pedestrian_{i}" mocap="true" pos="{x} {y} 0.9">'
    '<geom type="capsule" size="0.22 0.6" group="2" material="person"/>'
    '<geom type="sphere" size="0.12" pos="0 0 0.85" group="2" material="person"/></body>'
    for i, (x, y) in enumerate([(3.0, 1.0), (-2.5, -2.0), (5.0, -3.5)])
)


@pytest.mark.parametrize("columns", [LIDAR_COLUMNS, 1001])  # 1001: substeps of unequal size
def test_people_are_seen_where_they_are_when_each_column_fires(tmp_path, columns):
    model, data = _scene(tmp_path, ROOM + PEOPLE)
    lidar = _exact(model, data, columns=columns)
    T0 = _base_pose(model, data)
    # the robot drives forward at 1 m/s while turning at 0.8 rad/s, people walk at 2 m/s
    v, omega = 1.0, 0.8
    poses = _turning_poses(T0, omega, np.arange(SUBSTEPS + 1) * DT)
    poses[:, 0, 3] += v * np.arange(SUBSTEPS + 1) * DT
    sensor = lidar.sensor_poses(poses)
    origins, dirs = _world_rays(lidar, sensor)
    expected = np.empty((LIDAR_RINGS, columns))
    start_mocap = data.mocap_pos.copy()
    lidar.begin_scan()
    for k in range(SUBSTEPS):
        data.mocap_pos[:] = start_mocap + [0.0, 2.0 * k * DT, 0.0]
        mujoco.mj_forward(model, data)
        cols = lidar.column_substep == k
        expected[:, cols] = mujoco_cast(
            model, data, origins[:, cols].reshape(-1, 3), dirs[:, cols].reshape(-1, 3)
        ).reshape(LIDAR_RINGS, -1)
        lidar.cast_dynamic(data, k, poses[k], poses[k + 1])
    ranges = lidar.end_scan(poses)
    assert np.isfinite(expected).all()
    np.testing.assert_allclose(ranges, expected, atol=TOL)
    # people were hit, and only the columns that could see them were cast by MuJoCo
    static_only = _exact(model, data, columns=columns)
    static_ranges = static_only.end_scan(poses)  # no cast_dynamic: nobody recorded
    people_cols = (np.abs(ranges - static_ranges) > 0.05).any(axis=0)
    assert people_cols.sum() > 50 * columns / LIDAR_COLUMNS
    assert lidar.dynamic_columns_cast >= people_cols.sum()
    assert lidar.dynamic_columns_cast < 0.3 * columns

    # the sensor poses handed to cast_dynamic must be the scan's
    lidar.begin_scan()
    lidar.cast_dynamic(data, 3, poses[3], poses[5])
    with pytest.raises(ValueError, match=r"substep\(s\) \[3\]"):
        lidar.end_scan(poses)


def test_people_far_away_cost_nothing(tmp_path):
    far = PEOPLE.replace('pos="3.0 1.0 0.9"', 'pos="300 0 0.9"')
    far = far.replace('pos="-2.5 -2.0 0.9"', 'pos="0 -300 0.9"').replace(
        'pos="5.0 -3.5 0.9"', 'pos="0 0 300"'
    )
    model, data = _scene(tmp_path, ROOM + far)
    lidar = _exact(model, data)
    assert lidar.dynamic.active
    poses = np.repeat(_base_pose(model, data)[None], SUBSTEPS + 1, axis=0)
    ranges = lidar.scan(data, poses)
    assert lidar.dynamic_columns_cast == 0
    np.testing.assert_array_equal(ranges, _exact(model, data).end_scan(poses))


def test_model_without_people_makes_cast_dynamic_a_no_op(room):
    model, data = room
    lidar = _exact(model, data)
    assert not lidar.dynamic.active
    lidar.begin_scan()
    lidar.cast_dynamic(data, 0, np.eye(4), np.eye(4))  # no check, no work
    assert lidar.dynamic_columns_cast == 0


# ------------------------------------------------------------------------------ configuration
def test_default_config_is_a_vlp16():
    cfg = LidarConfig()
    assert (cfg.rings, cfg.columns, cfg.period) == (16, 1800, 0.1)
    np.testing.assert_allclose(cfg.elevations_deg, np.arange(-15, 16, 2))
    assert (cfg.min_range, cfg.max_range, cfg.range_noise_std) == (0.9, 100.0, 0.02)
    np.testing.assert_allclose(cfg.column_times[[0, 1, -1]], [0.0, 0.1 / 1800, 0.1 * 1799 / 1800])
    az = cfg.azimuths
    np.testing.assert_allclose(az[[0, 450, 900, 1350]], [np.pi, np.pi / 2, 0.0, -np.pi / 2])
    assert np.all(np.diff(az) < 0) and az.min() > -np.pi  # clockwise seen from above
    d = cfg.directions()
    np.testing.assert_allclose(np.linalg.norm(d, axis=-1), 1.0)
    np.testing.assert_allclose(np.rad2deg(np.arcsin(d[:, 0, 2])), cfg.elevations_deg)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"rings": 0}, r"rings must be an integer >= 1, got 0"),
        ({"rings": 2.5}, r"rings must be an integer"),
        ({"columns": 0}, r"columns must be an integer >= 1"),
        ({"rings": 4}, r"elevations_deg has 16 values but rings = 4"),
        ({"elevations_deg": tuple(range(16, 0, -1))}, r"strictly ascending"),
        ({"elevations_deg": (90.0,) + tuple(range(15))}, r"inside \(-90, 90\)"),
        ({"elevations_deg": "abc"}, r"elevations_deg must be a sequence of numbers"),
        ({"period": 0.0}, r"period must be > 0"),
        ({"period": float("nan")}, r"period must be a finite number"),
        ({"min_range": -1.0}, r"min_range must be >= 0"),
        ({"max_range": 0.5}, r"max_range must be > min_range = 0.9"),
        ({"range_noise_std": -0.01}, r"range_noise_std must be >= 0"),
        ({"range_noise_std": float("inf")}, r"range_noise_std must be a finite number"),
        ({"max_range": "far"}, r"max_range must be a finite number, got 'far'"),
    ],
)
def test_config_validation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        LidarConfig(**kwargs)


def test_config_is_frozen_and_custom_configs_work(room):
    cfg = LidarConfig(rings=4, columns=360, elevations_deg=[-10, -2, 3, 9], range_noise_std=0)
    assert cfg.elevations_deg == (-10.0, -2.0, 3.0, 9.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.rings = 8  # type: ignore[misc]
    model, data = room
    lidar = Vlp16(model, data, cfg)
    T0 = _base_pose(model, data)
    ranges = lidar.end_scan(np.repeat(T0[None], SUBSTEPS + 1, axis=0))
    assert ranges.shape == (4, 360)
    origins, dirs = _world_rays(lidar, np.repeat((T0 @ lidar.extrinsic)[None], 360, axis=0))
    np.testing.assert_allclose(ranges, _room_ranges(origins, dirs), atol=TOL)


def test_vlp16_argument_errors(room):
    model, data = room
    with pytest.raises(ValueError, match="extrinsic"):
        Vlp16(model, data, extrinsic=np.eye(3))
    lidar = _exact(model, data)
    with pytest.raises(ValueError, match=r"base_poses must have shape \(21, 4, 4\)"):
        lidar.end_scan(np.repeat(np.eye(4)[None], 20, axis=0))
    with pytest.raises(ValueError, match="whole number of physics steps"):
        Vlp16(model, data, LidarConfig(period=0.1013))
