"""Round trip through the rosbags reader (a standard tool): counts, stamps, payloads."""

from __future__ import annotations

import json

import numpy as np
from rosbags.rosbag2 import Reader

from slamgym.evaluation.trajectory import read_tum
from slamgym.rosbag import messages as M


def _messages(path, topic):
    with Reader(path) as reader:
        conns = [c for c in reader.connections if c.topic == topic]
        return [(ns, M.deserialize(raw, c.msgtype)) for c, ns, raw in reader.messages(conns)]


def test_topics_types_and_counts(recorded):
    path, log, _, env, summary = recorded
    steps = len(log) - 1
    want = {
        M.SCAN: steps,
        M.IMU: 20 * steps,
        M.ODOM: steps + 1,
        M.GROUND_TRUTH: steps + 1,
        M.JOINT_STATES: steps + 1,
        M.TF: steps + 1,
        M.TF_STATIC: 1,
        M.CLOCK: 20 * steps + 1,
    }
    with Reader(path) as reader:
        assert reader.ros_distro == "rosbags"
        got = {t: (i.msgtype, i.msgcount) for t, i in reader.topics.items()}
        assert reader.start_time == 0  # the reset state
        assert reader.end_time == M.to_ns(log[-1][1]["time"]) + 1  # exclusive end
    assert got == {t: (M.TOPIC_TYPES[t], n) for t, n in want.items()}  # no camera topic
    assert summary.counts == want
    meta = json.loads((path / "slamgym.json").read_text())
    assert meta["scenario"] == "Ramp30" and meta["seed"] == 3 and meta["steps"] == steps
    assert meta["config"]["encoder_ticks_per_rev"] == 4096
    assert meta["profile"] == "realistic" and meta["lidar_intensity"] == "calibrated_reflectivity"
    assert meta["realism"]["floor"]["din18202_row"] == 3
    assert meta["slamgym_version"]
    drawn = json.loads(json.dumps(env.episode_draws.as_dict()))  # the seed's run, as JSON
    assert meta["variation"] == "seeded" and meta["episode_draws"] == drawn


def test_scan_stamps_and_points_are_the_envs(recorded):
    path, log, _, env, _ = recorded
    scans = _messages(path, M.SCAN)
    for (ns, msg), (obs, info) in zip(scans, log[1:]):
        end = M.to_ns(info["time"])
        assert ns == end  # logged when the revolution is complete
        assert M.stamp_ns(msg.header) == end - 100_000_000  # stamped at its start
        assert msg.header.frame_id == "lidar"
        cloud = M.cloud_array(msg)
        pts, times, rings = env.lidar_points(obs["lidar"])
        hit = obs["lidar"] > 0
        assert len(cloud) == len(pts) > 10_000
        for i, axis in enumerate("xyz"):
            np.testing.assert_array_equal(cloud[axis], pts[:, i].astype(np.float32))
        np.testing.assert_array_equal(cloud["ring"], rings)
        np.testing.assert_array_equal(cloud["time"], times.astype(np.float32))
        np.testing.assert_array_equal(cloud["range"], obs["lidar"][hit])
        # a realistic recording: the unit's calibrated reflectivity of each return
        np.testing.assert_array_equal(cloud["intensity"], obs["lidar_intensity"][hit])
        assert cloud["intensity"].max() > 20


def test_imu_clock_encoders_truth_are_the_envs(recorded):
    path, log, _, env, _ = recorded
    imu = _messages(path, M.IMU)
    want_ns = [M.to_ns(t) for _, info in log[1:] for t in info["imu_time"]]
    assert [ns for ns, _ in imu] == want_ns
    assert [M.stamp_ns(m.header) for _, m in imu] == want_ns
    samples = np.array([M.imu_sample(m) for _, m in imu])
    np.testing.assert_array_equal(samples, np.concatenate([o["imu"] for o, _ in log[1:]]))
    cov = imu[0][1].angular_velocity_covariance
    assert cov[0] == cov[4] == cov[8] == env.imu.config.gyro_noise_std**2 > 0
    assert imu[0][1].linear_acceleration_covariance[4] == env.imu.config.accel_noise_std**2

    clock = _messages(path, M.CLOCK)
    assert [ns for ns, _ in clock] == want_ns + [M.to_ns(log[-1][1]["time"])]

    joints = _messages(path, M.JOINT_STATES)
    truth = _messages(path, M.GROUND_TRUTH)
    for (ns_j, j), (ns_g, g), (obs, info) in zip(joints, truth, log):
        assert ns_j == ns_g == M.to_ns(info["time"])
        np.testing.assert_array_equal(M.wheel_angles(j), obs["wheels"])
        np.testing.assert_allclose(M.odometry_pose(g), info["ground_truth"]["pose"], atol=1e-12)
        lin, ang = M.odometry_twist(g)
        R = info["ground_truth"]["pose"][:3, :3]
        np.testing.assert_allclose(R @ lin, info["ground_truth"]["linear_velocity"], atol=1e-12)
        np.testing.assert_allclose(R @ ang, info["ground_truth"]["angular_velocity"], atol=1e-12)

    tum = read_tum(path / "ground_truth.tum")
    np.testing.assert_allclose(tum.stamps, [i["time"] for _, i in log], atol=1e-9)
    np.testing.assert_allclose(tum.poses, [i["ground_truth"]["pose"] for _, i in log], atol=1e-12)


def test_wheel_odometry_and_tf_tree(recorded):
    from slamgym.evaluation.frontends import FrontendSpec, make_frontend

    path, log, _, env, _ = recorded
    wheel = make_frontend("wheel")
    wheel.reset(FrontendSpec.from_env(env))
    odom = _messages(path, M.ODOM)
    tf = _messages(path, M.TF)
    for (_, o), (_, t), (obs, info) in zip(odom, tf, log):
        pose = wheel.update(obs, info["time"])
        assert o.header.frame_id == "odom" and o.child_frame_id == "base_link"
        np.testing.assert_allclose(M.odometry_pose(o), pose, atol=1e-12)
        (tr,) = t.transforms
        assert (tr.header.frame_id, tr.child_frame_id) == ("odom", "base_link")
        np.testing.assert_allclose(
            M.pose_to_matrix(tr.transform.translation, tr.transform.rotation), pose, atol=1e-12
        )
    # eq. 3.2 moves the pose by v dt along the old heading: the twist must say the same
    v = np.array([M.odometry_twist(o)[0][0] for _, o in odom[1:]])
    xy = np.array([M.odometry_pose(o)[:2, 3] for _, o in odom])
    step = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    np.testing.assert_allclose(np.abs(v) * 0.1, step, atol=1e-9)
    assert v.max() > 0.3  # the robot drove

    ((_, static),) = _messages(path, M.TF_STATIC)
    frames = {(tr.header.frame_id, tr.child_frame_id): tr.transform for tr in static.transforms}
    assert set(frames) == {
        ("world", "odom"),
        ("base_link", "lidar"),
        ("base_link", "imu"),
        ("base_link", "camera"),
    }
    world_odom = frames[("world", "odom")]
    np.testing.assert_allclose(
        M.pose_to_matrix(world_odom.translation, world_odom.rotation),
        log[0][1]["ground_truth"]["pose"],
        atol=1e-12,
    )
    for key in ("lidar", "imu", "camera"):
        tr = frames[("base_link", key)]
        np.testing.assert_allclose(
            M.pose_to_matrix(tr.translation, tr.rotation), env.extrinsics[key], atol=1e-12
        )
