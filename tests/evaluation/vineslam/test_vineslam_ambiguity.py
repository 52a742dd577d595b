"""Issue #19's two synthetic cases: a corridor whose walls repeat every few metres, and a prior
that drifts by a known bias while the robot stands still."""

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

# a 30 m corridor, 4 m wide: pilasters on both walls, mirrored, every PERIOD m; only its two
# end walls (12 m behind, 18 m ahead of the robot) tell one bay from the next
PERIOD = 3.0
PILASTERS = [
    (np.array([x - 0.2, y0, 0.0]), np.array([x + 0.2, y0 + 0.3, 3.0]))
    for x in np.arange(-10.5, 17.0, PERIOD)
    for y0 in (-2.0, 1.7)
]
CORRIDOR = (np.array([-12.0, -2.0, 0.0]), np.array([18.0, 2.0, 3.0]), PILASTERS)


def _pose(x=0.0, y=0.0, yaw=0.0):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("z", yaw).as_matrix()
    T[:3, 3] = x, y, 0.0
    return T


def _map(scans):
    """Feature and semiplane maps from (observation, pose) pairs, each at its true pose."""
    cmap, pmap, smap = FeatureVoxelMap("line"), FeatureVoxelMap("plane"), SemiplaneMap()
    for (corners, planars, planes), pose in scans:
        R, t = pose[:3, :3], pose[:3, 3]
        cmap.insert(corners @ R.T + t)
        pmap.insert(planars @ R.T + t)
        for s in planes:
            smap.add(s.transformed(R, t))
    return cmap, pmap, smap


def _log_likelihood(R, t, observation, maps, ref):
    """The filter's weight (vineslam's defaults) of poses (R, t) for one observation."""
    (c, p, planes), (cmap, pmap, smap) = observation, maps
    ll = point_log_likelihood(R, t, c, cmap, 0.08, 5.0)
    ll += point_log_likelihood(R, t, p, pmap, 0.08, 20.0)
    pairs = associate(planes, smap, ref[:3, :3], ref[:3, 3])
    return ll + semiplane_log_likelihood(R, t, pairs, 0.005, 0.02)


def test_the_likelihood_prefers_the_true_bay_of_a_repeating_corridor(room_features):
    """A map of the whole corridor (its centre line driven, true poses); a scan at the truth
    (10 cm off that line, turned 2 deg) scored there and one period along the corridor (its
    ambiguity) each way. Within 6 m the three look alike (every pilaster lands on a mapped
    one): the weights differ by less than 6 log units (measured 0.03 and 4.2). The whole scan
    reaches the end walls, and the truth wins by more than 12 each way (17.7 and 24.1)."""
    rng = np.random.default_rng(11)
    truth = _pose(0.0, 0.1, math.radians(2.0))
    drive = [_pose(x) for x in np.arange(-10.5, 16.6, 0.75)]  # the centre line, every 0.75 m
    maps = _map((room_features(T, rng, CORRIDOR), T) for T in drive)
    poses = [truth, _pose(PERIOD) @ truth, _pose(-PERIOD) @ truth]  # along the corridor
    near = room_features(truth, rng, CORRIDOR, max_range=6.0)
    full = room_features(truth, rng, CORRIDOR)
    # each pose scored as a cloud gathered there would be: semiplanes associated at it
    ll_near, ll_full = (
        np.array([_log_likelihood(T[None, :3, :3], T[None, :3, 3], obs, maps, T)[0] for T in poses])
        for obs in (near, full)
    )
    assert np.all(np.abs(ll_near[1:] - ll_near[0]) < 6.0), ll_near
    assert np.all(ll_full[0] - ll_full[1:] > 12.0), ll_full


def test_the_filter_holds_its_pose_when_the_prior_drifts_by_a_known_bias(room_features):
    """The robot stands still in the room; the prior reports 5 mm forward and 0.1 deg left a
    scan (a LiDAR odometry drifting), so after 80 scans it is 0.40 m and 8 deg off. Every
    particle follows the prior with vineslam's default noise (no fallback); the map holds the
    weighted mean within 3 cm and 0.5 deg of the truth at every scan (measured 2.4 cm, 0.29
    deg: it lags the bias by a few scans' worth), and the lag does not grow (< 2.5 cm over
    the last 40 scans, measured 1.8)."""
    rng = np.random.default_rng(7)
    truth = _pose(0.5, -0.3, math.radians(25.0))
    maps = _map([(room_features(truth, rng), truth)])
    particles = ParticleSet.around(truth, 100)
    bias = _pose(0.005, 0.0, math.radians(0.1))
    prior = truth.copy()
    errors = []
    for _ in range(80):
        prior = prior @ bias
        propagate(particles, bias, MotionNoise(), rng)
        obs = room_features(truth, rng)
        particles.log_w = _log_likelihood(particles.R, particles.t, obs, maps, particles.mean())
        estimate = particles.mean()
        errors.append(
            (
                np.linalg.norm(estimate[:3, 3] - truth[:3, 3]),
                np.degrees(Rotation.from_matrix(estimate[:3, :3].T @ truth[:3, :3]).magnitude()),
            )
        )
        particles = particles.select(systematic_resample(particles.weights, rng))
    errors = np.array(errors)
    assert np.linalg.norm(prior[:3, 3] - truth[:3, 3]) > 0.39  # the drift as stated
    assert errors[:, 0].max() < 0.03, errors[:, 0].max()
    assert errors[:, 1].max() < 0.5, errors[:, 1].max()
    assert errors[40:, 0].max() < 0.025, errors[40:, 0].max()
