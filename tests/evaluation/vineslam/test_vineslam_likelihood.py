"""The filter's core loop converges on a known pose in a room from a spread of particles."""

import math

import numpy as np
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends.vineslam_pf.likelihood import (
    associate,
    point_log_likelihood,
    semiplane_log_likelihood,
)
from slamgym.evaluation.frontends.vineslam_pf.motion import MotionNoise, propagate
from slamgym.evaluation.frontends.vineslam_pf.particles import ParticleSet
from slamgym.evaluation.frontends.vineslam_pf.resampling import systematic_resample
from slamgym.evaluation.frontends.vineslam_pf.semiplanes import SemiplaneMap
from slamgym.evaluation.frontends.vineslam_pf.voxel_map import FeatureVoxelMap


def _pose(x, y, z, roll, pitch, yaw):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
    T[:3, 3] = x, y, z
    return T


def test_point_likelihood_peaks_at_the_true_pose(room_features):
    rng = np.random.default_rng(0)
    truth = _pose(0.3, -0.4, 0.0, 0.0, 0.0, 0.2)
    corners, planars, _ = room_features(truth, rng)
    grid = FeatureVoxelMap("plane")
    grid.insert(planars @ truth[:3, :3].T + truth[:3, 3])
    c2, p2, _ = room_features(truth, rng)  # a second, noisy scan
    shifts = np.linspace(-0.2, 0.2, 9)
    poses = [truth @ _pose(dx, 0, 0, 0, 0, 0) for dx in shifts]
    R = np.stack([T[:3, :3] for T in poses])
    t = np.stack([T[:3, 3] for T in poses])
    ll = point_log_likelihood(R, t, p2, grid, 0.08, 20.0)
    assert int(np.argmax(ll)) == 4  # no shift
    assert ll[4] - ll[0] > 1.0 and ll[4] - ll[-1] > 1.0


def test_filter_converges_from_a_spread(room_features):
    """Map from one scan at the true pose; particles spread uniformly +-0.5 m in x and y,
    +-10 deg in yaw, +-0.1 m in z and +-2 deg in roll and pitch around a centre 0.3 m and
    5 deg off the truth; the weighted mean converges to < 5 cm and < 1 deg within 15 updates
    on fresh noisy scans from the true pose."""
    rng = np.random.default_rng(3)
    truth = _pose(0.5, -0.3, 0.0, 0.0, 0.0, math.radians(25.0))
    corners, planars, planes = room_features(truth, rng)
    Rt, tt = truth[:3, :3], truth[:3, 3]
    cmap, pmap, smap = FeatureVoxelMap("line"), FeatureVoxelMap("plane"), SemiplaneMap()
    cmap.insert(corners @ Rt.T + tt)
    pmap.insert(planars @ Rt.T + tt)
    for s in planes:
        smap.add(s.transformed(Rt, tt))
    assert len(smap) >= 4  # floor, ceiling, walls

    n = 300
    spread = np.array([0.5, 0.5, 0.1, math.radians(2), math.radians(2), math.radians(10)])
    x0 = np.r_[tt + [0.25, -0.15, 0.05], 0.01, -0.01, math.radians(30.0)]
    particles = ParticleSet.from_xyzrpy(x0 + rng.uniform(-1, 1, (n, 6)) * spread)
    start_err = np.linalg.norm(particles.mean()[:3, 3] - tt)
    noise = MotionNoise(floor_trans=0.01, floor_rot=math.radians(0.3), off_plane_scale=0.5)
    for _ in range(15):
        propagate(particles, np.eye(4), noise, rng)
        c, p, obs_planes = room_features(truth, rng)
        ref = particles.mean()
        ll = point_log_likelihood(particles.R, particles.t, c, cmap, 0.08, 5.0)
        ll += point_log_likelihood(particles.R, particles.t, p, pmap, 0.08, 20.0)
        pairs = associate(obs_planes, smap, ref[:3, :3], ref[:3, 3])
        ll += semiplane_log_likelihood(particles.R, particles.t, pairs, 0.01, 0.03)
        particles.log_w = ll
        estimate = particles.mean()
        particles = particles.select(systematic_resample(particles.weights, rng))
    err = np.linalg.norm(estimate[:3, 3] - tt)
    angle = np.degrees(Rotation.from_matrix(estimate[:3, :3].T @ Rt).magnitude())
    assert start_err > 0.25
    assert err < 0.05, err
    assert angle < 1.0, angle


def test_a_share_on_the_fallback_motion_holds_the_pose_when_the_prior_spins(room_features):
    """The robot stands still; the prior reports a 10 deg turn per scan (a LiDAR odometry
    failing). 80 % of the particles follow it, 20 % the fallback (no motion); after 10 scans
    the weighted mean is still at the true pose (< 3 cm, < 1 deg): the map's likelihood picks
    the fallback's particles every scan."""
    rng = np.random.default_rng(5)
    truth = _pose(0.5, -0.3, 0.0, 0.0, 0.0, math.radians(25.0))
    corners, planars, planes = room_features(truth, rng)
    Rt, tt = truth[:3, :3], truth[:3, 3]
    cmap, pmap, smap = FeatureVoxelMap("line"), FeatureVoxelMap("plane"), SemiplaneMap()
    cmap.insert(corners @ Rt.T + tt)
    pmap.insert(planars @ Rt.T + tt)
    for s in planes:
        smap.add(s.transformed(Rt, tt))
    particles = ParticleSet.around(truth, 100)
    spin = _pose(0.0, 0.0, 0.0, 0.0, 0.0, math.radians(10.0))
    noise = MotionNoise()
    for _ in range(10):
        fb = rng.random(len(particles)) < 0.2
        propagate(particles, np.eye(4), noise, rng, fb)
        propagate(particles, spin, noise, rng, ~fb)
        c, p, obs_planes = room_features(truth, rng)
        ref = particles.mean()
        ll = point_log_likelihood(particles.R, particles.t, c, cmap, 0.08, 5.0)
        ll += point_log_likelihood(particles.R, particles.t, p, pmap, 0.08, 20.0)
        pairs = associate(obs_planes, smap, ref[:3, :3], ref[:3, 3])
        ll += semiplane_log_likelihood(particles.R, particles.t, pairs, 0.005, 0.02)
        particles.log_w = ll
        assert fb[int(np.argmax(ll))]
        estimate = particles.mean()
        particles = particles.select(systematic_resample(particles.weights, rng))
    err = np.linalg.norm(estimate[:3, 3] - tt)
    angle = np.degrees(Rotation.from_matrix(estimate[:3, :3].T @ Rt).magnitude())
    assert err < 0.03, err
    assert angle < 1.0, angle
