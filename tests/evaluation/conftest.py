"""Shared data for the evaluation tests: a simulated robot run with drifting odometry, and evo
(the oracle) run on the same arrays."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from slamgym.evaluation.trajectory import Trajectory


def drifting_run(
    n_poses: int = 3000,
    seed: int = 0,
    rate_hz: float = 10.0,
    t0: float = 1000.0,
    drift: float = 1.0,
) -> tuple[Trajectory, Trajectory]:
    """Ground truth of a robot driving loops through a hall (with stops, a ramp, small roll and
    pitch), and an odometry estimate in its own odom frame: the true increments with noise
    proportional to the step, a yaw bias and a random walk, so the error drifts like a real
    front-end's. Stationary stretches are exact repeats in both (ties in pair selection)."""
    rng = np.random.default_rng(seed)
    dt = 1.0 / rate_hz
    t = np.arange(n_poses) * dt
    v = 0.8 * np.clip((t - 3.0) / 2.0, 0.0, 1.0)  # stands still for 3 s, then drives
    v[(t % 120.0 > 60.0) & (t % 120.0 < 64.0)] = 0.0  # a stop every two minutes
    omega = 0.25 * np.sin(2 * np.pi * t / 47.0) + 0.12 * np.sign(np.sin(2 * np.pi * t / 90.0))
    yaw = np.concatenate([[0.3], 0.3 + np.cumsum(omega[:-1] * (v[:-1] > 0)) * dt])
    step = v * dt
    xy = np.zeros((n_poses, 2))
    xy[1:] = np.cumsum(step[:-1, None] * np.c_[np.cos(yaw[:-1]), np.sin(yaw[:-1])], axis=0)
    s = np.concatenate([[0.0], np.cumsum(step[:-1])])
    z = 1.5 * np.clip((s % 150.0 - 60.0) / 20.0, 0.0, 1.0) * (s % 150.0 < 100.0)  # a ramp
    pitch = 0.02 * np.sin(s / 3.0)
    roll = 0.015 * np.sin(s / 5.0 + 1.0)
    gt = np.tile(np.eye(4), (n_poses, 1, 1))
    gt[:, :3, :3] = Rotation.from_euler("ZYX", np.c_[yaw, pitch, roll]).as_matrix()
    gt[:, :3, 3] = np.c_[xy + [12.0, -4.0], z + 0.3]

    est = np.empty_like(gt)
    est[0] = np.eye(4)
    bias = 0.002 * drift  # rad per metre of yaw bias
    walk = np.zeros(3)
    for k in range(1, n_poses):
        ds = np.linalg.norm(gt[k, :3, 3] - gt[k - 1, :3, 3])
        if ds == 0.0:
            est[k] = est[k - 1]  # an odometry that stands still when the robot does
            continue
        rel = np.linalg.inv(gt[k - 1]) @ gt[k]
        walk += rng.normal(0.0, 0.0002 * drift, 3) * np.sqrt(ds)
        noise = np.eye(4)
        rotvec = rng.normal(0.0, 0.004 * drift, 3) * ds + walk * ds + [0.0, 0.0, bias * ds]
        noise[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
        noise[:3, 3] = rng.normal(0.0, 0.02 * drift, 3) * ds + [0.01 * drift * ds, 0.0, 0.0]
        est[k] = est[k - 1] @ rel @ noise
    stamps = t0 + t
    return Trajectory(stamps, gt, name="ground truth"), Trajectory(stamps, est, name="estimate")


def to_evo(traj: Trajectory):
    from evo.core.trajectory import PoseTrajectory3D

    return PoseTrajectory3D(poses_se3=list(traj.poses), timestamps=np.array(traj.stamps))


def evo_numbers(gt: Trajectory, est: Trajectory, delta_m: float, pairs_from_reference=False):
    """evo's ATE / RTE / RRE on the same arrays, the way the seed's toolkit calls it."""
    from evo.core import metrics, sync
    from evo.core.metrics import PoseRelation, StatisticsType, Unit

    ref, e = sync.associate_trajectories(to_evo(gt), to_evo(est), max_diff=0.01)
    aligned = copy.deepcopy(e)
    aligned.align(ref, correct_scale=False)
    ape = metrics.APE(PoseRelation.translation_part)
    ape.process_data((ref, aligned))
    out = {"ate_m": ape.get_statistic(StatisticsType.rmse), "n_poses": ref.num_poses}
    for key, relation in (
        ("rte", PoseRelation.translation_part),
        ("rre", PoseRelation.rotation_angle_deg),
    ):
        kwargs = {"pairs_from_reference": True} if pairs_from_reference else {}
        rpe = metrics.RPE(
            relation,
            delta=delta_m,
            delta_unit=Unit.meters,
            rel_delta_tol=0.1,
            all_pairs=True,
            **kwargs,
        )
        rpe.process_data((ref, e))
        out[key] = rpe.get_statistic(StatisticsType.mean)
        out["delta_ids"] = rpe.delta_ids
    out["rte_pct"] = out.pop("rte") / delta_m * 100.0
    out["rre_deg_per_m"] = out.pop("rre") / delta_m
    return out


# The helpers as fixtures: test directories here are not packages, so tests cannot import them.
@pytest.fixture(scope="session")
def make_run():
    return drifting_run


@pytest.fixture(scope="session")
def evo_oracle():
    return evo_numbers


@pytest.fixture(scope="session")
def evo_traj():
    return to_evo


@pytest.fixture(scope="session")
def run3000():
    return drifting_run(3000, seed=1)
