"""Ray casting: the Embree static scene and the MuJoCo dynamic caster against plain mj_multiRay."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from slamgym.sensors.dynamic_caster import DynamicCaster
from slamgym.sensors.raycast import (
    RaycastError,
    StaticScene,
    mujoco_cast,
    static_triangles,
)

TOL = 1e-3  # m


def _model(worldbody: str, asset: str = "") -> tuple[mujoco.MjModel, mujoco.MjData]:
    xml = f"<mujoco><asset>{asset}</asset><worldbody>{worldbody}</worldbody></mujoco>"
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def _random_boxes(rng: np.random.Generator, n: int, extent: float = 15.0) -> str:
    geoms = []
    for i in range(n):
        pos = rng.uniform([-extent, -extent, 0.0], [extent, extent, 3.0])
        size = rng.uniform(0.1, 1.5, 3)
        euler = rng.uniform(-180, 180, 3)
        geoms.append(
            f'<geom name="box{i}" type="box" pos="{pos[0]} {pos[1]} {pos[2]}" '
            f'size="{size[0]} {size[1]} {size[2]}" euler="{euler[0]} {euler[1]} {euler[2]}"/>'
        )
    return "\n".join(geoms)


def _lidar_fan(n_rings: int = 16, n_cols: int = 1800) -> np.ndarray:
    el = np.deg2rad(np.linspace(-15, 15, n_rings))[:, None]
    az = (np.pi - 2 * np.pi * np.arange(n_cols) / n_cols)[None, :]
    d = np.stack(np.broadcast_arrays(np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)))
    return np.moveaxis(d, 0, -1).reshape(-1, 3)


def _unit(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _same(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per ray: both miss, or both hit within TOL."""
    both_miss = np.isinf(a) & np.isinf(b)
    with np.errstate(invalid="ignore"):
        close = np.abs(a - b) <= TOL
    return both_miss | close


# ------------------------------------------------------------------------------ static scene
def test_embree_matches_mj_multiray_on_cluttered_scene():
    rng = np.random.default_rng(7)
    model, data = _model('<geom name="floor" type="plane" size="0 0 1"/>' + _random_boxes(rng, 80))
    scene = StaticScene(model, data)
    assert scene.n_triangles == 80 * 12 + 2

    # a full 28,800-ray VLP-16 fan from one origin, and random rays from many origins
    origin = np.array([0.3, -0.2, 0.96])
    fan = _lidar_fan()
    assert len(fan) == 28_800
    got = scene.cast(origin, fan)
    ref = mujoco_cast(model, data, origin, fan, groups=(0,))
    assert np.isfinite(ref).mean() > 0.75  # the scene is cluttered: most rays hit
    agree = _same(got, ref)
    assert agree.mean() >= 1 - 1e-4, f"{(~agree).sum()} of {len(fan)} rays disagree"
    hit = np.isfinite(got) & np.isfinite(ref)
    assert np.median(np.abs(got[hit] - ref[hit])) < 1e-5

    origins = rng.uniform([-10, -10, 0.2], [10, 10, 2.5], (500, 3)).repeat(20, axis=0)
    dirs = _unit(rng, len(origins))
    got = scene.cast(origins, dirs)
    ref = mujoco_cast(model, data, origins, dirs, groups=(0,))
    agree = _same(got, ref)
    assert agree.mean() >= 1 - 1e-3, f"{(~agree).sum()} of {len(dirs)} rays disagree"


def test_plane_sizes_and_mesh_geoms_match_mujoco():
    asset = (
        '<mesh name="tetra" vertex="0 0 0  1 0 0  0 1 0  0 0 1"/>'
        '<mesh name="cube" vertex="-1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  '
        '-1 1 1"/>'
    )
    world = (
        '<geom type="plane" size="0 0 1"/>'
        '<geom type="plane" size="2 3 1" pos="0 0 1.5" euler="0 180 0"/>'  # a finite ceiling quad
        '<geom type="mesh" mesh="tetra" pos="3 0 0.5" euler="10 20 30"/>'
        '<geom type="mesh" mesh="cube" pos="-3 1 1" euler="0 0 40"/>'
    )
    model, data = _model(world, asset)
    rng = np.random.default_rng(3)
    origins = rng.uniform([-1, -1, 0.5], [1, 1, 1.0], (2000, 3))
    dirs = _unit(rng, len(origins))
    got = StaticScene(model, data).cast(origins, dirs)
    ref = mujoco_cast(model, data, origins, dirs, groups=(0,))
    assert np.isfinite(ref).sum() > 1000
    assert _same(got, ref).mean() >= 0.999
    # rays straight up from under the finite quad hit it at 1.5 - z; beside it they miss
    up = np.tile([0.0, 0.0, 1.0], (2, 1))
    d = StaticScene(model, data).cast(np.array([[0.5, 0.5, 1.0], [2.5, 0.0, 1.0]]), up)
    np.testing.assert_allclose(d[0], 0.5, atol=1e-6)
    assert np.isinf(d[1])


def test_invisible_geoms_are_skipped_like_mujoco():
    asset = '<material name="ghost" rgba="1 1 1 0"/>'
    world = (
        '<geom type="box" size="0.1 1 1" pos="2 0 0" material="ghost"/>'
        '<geom type="box" size="0.1 1 1" pos="3 0 0" rgba="1 1 1 0"/>'
        '<geom type="box" size="0.1 1 1" pos="4 0 0"/>'
    )
    model, data = _model(world, asset)
    d = StaticScene(model, data).cast(np.zeros(3), np.array([[1.0, 0.0, 0.0]]))
    ref = mujoco_cast(model, data, np.zeros(3), np.array([[1.0, 0.0, 0.0]]))
    np.testing.assert_allclose(d, [3.9], atol=1e-6)
    np.testing.assert_allclose(ref, [3.9], atol=1e-9)


def test_box_triangles_cover_the_box():
    model, data = _model('<geom type="box" size="1 2 3" pos="1 2 3" euler="30 40 50"/>')
    verts, faces, owner = static_triangles(model, data)
    assert faces.shape == (12, 3) and (owner == 0).all()
    # corners at +-size in the box frame; each triangle lies on one face (shares exactly one
    # local coordinate), and each of the 6 faces gets 2 triangles
    local = (verts - data.geom_xpos[0]) @ data.geom_xmat[0].reshape(3, 3)
    np.testing.assert_allclose(np.abs(local), np.tile([1.0, 2.0, 3.0], (len(local), 1)))
    faces_hit = []
    for tri in faces:
        shared = np.isclose(local[tri], local[tri][0]).all(axis=0)
        assert shared.sum() == 1
        axis = int(np.flatnonzero(shared)[0])
        faces_hit.append((axis, bool(local[tri][0, axis] > 0)))
    assert sorted(faces_hit) == sorted([(a, s) for a in range(3) for s in (False, True)] * 2)


@pytest.mark.parametrize(
    "geom, match",
    [
        ('<geom name="ball" type="sphere" size="0.5"/>', r"'ball'.*SPHERE.*height field and mesh"),
        ('<geom name="post" type="cylinder" size="0.2 1"/>', r"'post'.*CYLINDER"),
        ('<body name="cart"><freejoint/><geom name="crate" type="box" size="1 1 1"/></body>',
         r"'crate'.*body 'cart'.*can move"),
    ],
)  # fmt: skip
def test_static_scene_refuses_what_it_cannot_represent(geom, match):
    model, data = _model(geom)
    with pytest.raises(RaycastError, match=match):
        StaticScene(model, data)


def test_empty_static_scene_misses_everything():
    model, data = _model('<geom type="sphere" size="1" group="4" pos="0 0 5"/>')
    d = StaticScene(model, data).cast(np.zeros(3), np.array([[0, 0, 1.0]]))
    assert np.isinf(d).all()


def test_mujoco_cast_refuses_robot_groups():
    model, data = _model('<geom type="box" size="1 1 1"/>')
    with pytest.raises(RaycastError, match="robot"):
        mujoco_cast(model, data, np.zeros(3), np.array([[1.0, 0, 0]]), groups=(0, 1))


# ------------------------------------------------------------------------------ dynamic caster
def _people_scene(rng: np.random.Generator, n: int, extent: float = 12.0) -> str:
    """n pedestrians (capsule body + sphere head, group 2, mocap) among static boxes (group 0)."""
    bodies = []
    for i in range(n):
        x, y = rng.uniform(-extent, extent, 2)
        tilt = rng.uniform(-20, 20, 2)
        bodies.append(
            f'<body name="pedestrian_{i}" mocap="true" pos="{x} {y} 0.9" '
            f'euler="{tilt[0]} {tilt[1]} 0">'
            '<geom type="capsule" size="0.22 0.6" group="2"/>'
            '<geom type="sphere" size="0.12" pos="0 0 0.85" group="2"/></body>'
        )
    return '<geom type="plane" size="0 0 1"/>' + _random_boxes(rng, 30) + "".join(bodies)


def test_dynamic_caster_sees_only_group_2():
    rng = np.random.default_rng(11)
    model, data = _model(_people_scene(rng, 12))
    caster = DynamicCaster(model)
    assert caster.active and len(caster.geom_ids) == 24
    origin = np.array([0.0, 0.0, 1.0])
    fan = _lidar_fan()
    got = caster.cast(data, origin, fan)
    ref = mujoco_cast(model, data, origin, fan, groups=(2,))
    assert np.isfinite(ref).sum() > 100
    assert _same(got, ref).all()
    # combined static + dynamic = the nearer of the two
    combined = np.minimum(StaticScene(model, data).cast(origin, fan), got)
    ref_all = mujoco_cast(model, data, origin, fan, groups=(0, 2))
    assert _same(combined, ref_all).mean() >= 1 - 1e-4


def test_cast_snapshot_uses_the_recorded_poses_not_the_current_ones():
    rng = np.random.default_rng(5)
    model, data = _model(_people_scene(rng, 6, extent=5.0))
    caster = DynamicCaster(model)
    origin = np.array([0.0, 0.0, 1.0])
    fans = _lidar_fan(16, 360).reshape(16, 360, 3).swapaxes(0, 1)  # 360 columns of 16 rays
    home = data.mocap_pos.copy()

    def cast_now() -> np.ndarray:
        mujoco.mj_forward(model, data)
        return mujoco_cast(model, data, origin, fans.reshape(-1, 3), groups=(2,)).reshape(360, 16)

    data.mocap_pos[:, :2] += rng.uniform(-2.0, 2.0, (len(home), 2))  # everybody walks ...
    recorded = cast_now()
    snap = caster.snapshot(data)
    data.mocap_pos[:] = home  # ... and back to where the model starts
    now = cast_now()
    got = caster.cast_snapshot(snap, np.tile(origin, (360, 1)), fans)
    assert np.isfinite(recorded).sum() > 50
    assert not _same(recorded, now).all()
    assert _same(got, recorded).all()


def test_cull_never_drops_a_hit_and_culls_most_columns():
    rng = np.random.default_rng(2)
    model, data = _model(_people_scene(rng, 8, extent=15.0))
    caster = DynamicCaster(model)
    n_cols = 1800
    az = np.pi - 2 * np.pi * np.arange(n_cols) / n_cols
    band = (np.deg2rad(-15), np.deg2rad(15))
    for trial in range(5):
        origin = rng.uniform([-3, -3, 0.8], [3, 3, 1.2])
        yaw = rng.uniform(-np.pi, np.pi)
        R = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
        keep = caster.cull(
            data.geom_xpos[caster.geom_ids],
            np.tile(origin, (n_cols, 1)),
            np.tile(R, (n_cols, 1, 1)),
            az,
            band,
        ).any(axis=1)
        fan = _lidar_fan() @ R.T
        hits = np.isfinite(mujoco_cast(model, data, origin, fan, groups=(2,)).reshape(16, n_cols))
        hit_cols = hits.any(axis=0)
        assert hit_cols.any(), f"trial {trial}: nobody in view, the test proves nothing"
        assert not (hit_cols & ~keep).any(), f"trial {trial}: culling dropped a hit"
        assert keep.mean() < 0.35, f"trial {trial}: culling kept {keep.mean():.0%} of columns"
        # the half-plane test on the capsules' axes is tighter and still drops nothing
        forward = np.stack([np.cos(az), np.sin(az), np.zeros(n_cols)], 1) @ R.T
        up = np.tile(R[:, 2], (n_cols, 1))
        ends = caster.segment_ends(caster.snapshot(data))
        fans = caster.fan_mask(ends, np.tile(origin, (n_cols, 1)), forward, up)
        tight = fans.any(axis=1)
        assert not (hit_cols & ~tight).any(), f"trial {trial}: fan test dropped a hit"
        assert tight.sum() < 0.6 * keep.sum()
        assert tight.sum() < 3 * hit_cols.sum() + 20


def test_cull_respects_cutoff_and_elevation_band():
    model, data = _model(
        '<body mocap="true" pos="150 0 1"><geom type="sphere" size="0.3" group="2"/></body>'
        '<body mocap="true" pos="0 5 40"><geom type="sphere" size="0.3" group="2"/></body>'
    )
    caster = DynamicCaster(model)
    n = 1800
    az = np.pi - 2 * np.pi * np.arange(n) / n
    keep = caster.cull(
        data.geom_xpos[caster.geom_ids],
        np.zeros((n, 3)),
        np.tile(np.eye(3), (n, 1, 1)),
        az,
        (np.deg2rad(-15), np.deg2rad(15)),
        cutoff=100.0,
    )
    assert not keep.any()  # one is beyond the cutoff, the other far above the top ring


def test_dynamic_caster_without_dynamic_geoms_is_inactive():
    model, data = _model('<geom type="box" size="1 1 1"/>')
    caster = DynamicCaster(model)
    assert not caster.active
    assert np.isinf(caster.cast(data, np.zeros(3), _lidar_fan(2, 10))).all()


def test_dynamic_geom_welded_to_world_is_an_error():
    model, _ = _model('<geom name="statue" type="sphere" size="0.3" group="2"/>')
    with pytest.raises(RaycastError, match="'statue'.*welded to the world"):
        DynamicCaster(model)
