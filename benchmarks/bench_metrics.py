"""Metrics benchmark: slamgym's ATE + RTE + RRE against evo's on the same trajectories, one run.

``bench_metrics(n_poses=7000, deltas=(10.0, 1.0), repeats=5)`` builds a drifting odometry run
(a robot driving loops at 10 Hz, the estimate in its own odom frame with 2 % of its poses
dropped and +-4 ms stamp jitter), then times, with ``time.perf_counter``, per Δ:

* ``slamgym``: ``metrics.evaluate`` (association, SE(3) alignment, ATE, RTE and RRE);
* ``evo``: what the seed's toolkit runs: ``sync.associate_trajectories``, ``align`` + ``APE``
  (translation part), and two ``RPE`` (translation part, rotation angle in degrees) with
  ``delta_unit=meters, all_pairs=True, rel_delta_tol=0.1``.

It returns, per Δ, both medians over ``repeats`` runs, the speed-up, and the largest relative
difference between the two sets of numbers (they must agree to 1e-6). Run
``python benchmarks/bench_metrics.py`` for a table.
"""

from __future__ import annotations

import argparse
import copy
import json
import time

import numpy as np
from scipy.spatial.transform import Rotation

from slamgym.evaluation.metrics import evaluate
from slamgym.evaluation.trajectory import Trajectory


def simulated_run(n_poses: int = 7000, seed: int = 0) -> tuple[Trajectory, Trajectory]:
    """Ground truth (loops with stops and a ramp, 10 Hz) and a drifting estimate with gaps."""
    rng = np.random.default_rng(seed)
    t = np.arange(n_poses) * 0.1
    v = 0.8 * np.clip((t - 2.0) / 2.0, 0.0, 1.0)
    omega = 0.25 * np.sin(2 * np.pi * t / 47.0) + 0.12 * np.sign(np.sin(2 * np.pi * t / 90.0))
    yaw = np.concatenate([[0.0], np.cumsum(omega[:-1] * (v[:-1] > 0)) * 0.1])
    xy = np.zeros((n_poses, 2))
    xy[1:] = np.cumsum((v[:-1] * 0.1)[:, None] * np.c_[np.cos(yaw[:-1]), np.sin(yaw[:-1])], 0)
    s = np.concatenate([[0.0], np.cumsum(v[:-1] * 0.1)])
    gt = np.tile(np.eye(4), (n_poses, 1, 1))
    gt[:, :3, :3] = Rotation.from_euler("ZYX", np.c_[yaw, 0.02 * np.sin(s / 3), 0 * s]).as_matrix()
    gt[:, :3, 3] = np.c_[xy, 1.5 * np.clip((s % 150.0 - 60.0) / 20.0, 0.0, 1.0)]
    # odometry: true increments composed with noise proportional to the step (drift)
    rel = np.linalg.inv(gt[:-1]) @ gt[1:]
    ds = np.linalg.norm(rel[:, :3, 3], axis=1)
    noise = np.tile(np.eye(4), (n_poses - 1, 1, 1))
    rotvec = (rng.normal(0.0, 0.004, (n_poses - 1, 3)) + [0.0, 0.0, 0.002]) * ds[:, None]
    noise[:, :3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    noise[:, :3, 3] = rng.normal(0.0, 0.02, (n_poses - 1, 3)) * ds[:, None]
    est = np.empty_like(gt)
    est[0] = np.eye(4)
    for k, step in enumerate(rel @ noise, start=1):
        est[k] = est[k - 1] @ step
    keep = np.sort(rng.permutation(n_poses)[: int(0.98 * n_poses)])
    jitter = rng.uniform(-0.004, 0.004, len(keep))
    return Trajectory(t, gt), Trajectory(t[keep] + jitter, est[keep])


def evo_evaluate(gt: Trajectory, est: Trajectory, delta_m: float) -> dict:
    """ATE / RTE / RRE with evo, as the seed's toolkit computes them."""
    from evo.core import metrics, sync
    from evo.core.metrics import PoseRelation, StatisticsType, Unit
    from evo.core.trajectory import PoseTrajectory3D

    ref = PoseTrajectory3D(poses_se3=list(gt.poses), timestamps=np.array(gt.stamps))
    e = PoseTrajectory3D(poses_se3=list(est.poses), timestamps=np.array(est.stamps))
    ref, e = sync.associate_trajectories(ref, e, max_diff=0.01)
    aligned = copy.deepcopy(e)
    aligned.align(ref, correct_scale=False)
    ape = metrics.APE(PoseRelation.translation_part)
    ape.process_data((ref, aligned))
    out = {"ate_m": ape.get_statistic(StatisticsType.rmse)}
    for key, relation, scale in (
        ("rte_pct", PoseRelation.translation_part, 100.0),
        ("rre_deg_per_m", PoseRelation.rotation_angle_deg, 1.0),
    ):
        rpe = metrics.RPE(relation, delta_m, Unit.meters, rel_delta_tol=0.1, all_pairs=True)
        rpe.process_data((ref, e))
        out[key] = rpe.get_statistic(StatisticsType.mean) / delta_m * scale
    return out


def _median_seconds(fn, repeats: int) -> tuple[float, object]:
    samples, value = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        value = fn()
        samples.append(time.perf_counter() - t0)
    return float(np.median(samples)), value


def bench_metrics(
    n_poses: int = 7000, deltas=(10.0, 1.0), repeats: int = 5, seed: int = 0
) -> dict[str, dict]:
    """``{"delta_10m": {"slamgym_ms", "evo_ms", "speedup", "max_rel_diff", ...}, ...}``."""
    gt, est = simulated_run(n_poses, seed)
    results = {}
    for delta in deltas:
        ours_s, ours = _median_seconds(lambda d=delta: evaluate(gt, est, delta_m=d), repeats)
        evo_s, theirs = _median_seconds(lambda d=delta: evo_evaluate(gt, est, d), repeats)
        rel = max(abs(getattr(ours, k) - v) / abs(v) for k, v in theirs.items())
        results[f"delta_{delta:g}m"] = {
            "n_poses": n_poses,
            "n_pairs": ours.n_pairs,
            "slamgym_ms": ours_s * 1e3,
            "evo_ms": evo_s * 1e3,
            "speedup": evo_s / ours_s,
            "max_rel_diff": rel,
            "ate_m": ours.ate_m,
            "rte_pct": ours.rte_pct,
            "rre_deg_per_m": ours.rre_deg_per_m,
        }
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--poses", type=int, default=7000, help="ground-truth poses (7000)")
    parser.add_argument("--repeats", type=int, default=5, help="runs per side; medians (5)")
    parser.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    args = parser.parse_args()
    results = bench_metrics(args.poses, repeats=args.repeats)
    print(f"{'':10} {'pairs':>6} {'slamgym ms':>11} {'evo ms':>9} {'speed-up':>9} {'max rel':>9}")
    for name, r in results.items():
        print(
            f"{name:10} {r['n_pairs']:6d} {r['slamgym_ms']:11.2f} {r['evo_ms']:9.1f} "
            f"{r['speedup']:8.0f}x {r['max_rel_diff']:9.1e}"
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()
