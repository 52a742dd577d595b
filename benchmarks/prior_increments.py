"""How precise each VineSLAM prior's scan-to-scan increment is, against the truth's.

For each ``--priors`` entry the drive (recorded once by ``odometry_replay.py``'s
:func:`load_drive`) is run through that prior, and every increment base_link(k-1)<-base_link(k)
is compared with the truth's: the error E = truth^-1 prior, in the body frame. Each increment is
the one a ``vineslam`` filter on that prior moves its particles by
(``VineSlam.prior_increment``: for ``wheel`` the wheels' translation with the gyro's roll,
pitch and blended yaw; for the LiDAR priors their own poses'). One JSON line per prior:

* ``mad``: robust standard deviations (1.4826 x the median absolute deviation) of the error
  along body x / y / z (mm) and about x / y / z (deg);
* ``fit``: the Gaussian error model ``sigma = floor + per_m |d| + per_rad |theta|`` fitted by
  maximum likelihood (three passes, each dropping the scans beyond 4 sigma), for the in-plane
  translation (x, y), z, yaw and roll / pitch: the shape of
  :class:`~slamgym.evaluation.frontends.vineslam_pf.motion.MotionNoise`.

    .venv/bin/python benchmarks/prior_increments.py --scenario Ramp15 --laps 1 --seed 1 \\
        --cache /tmp/ramp15_s1.pkl --priors wheel,lidar
"""

from __future__ import annotations

import argparse
import json

import numpy as np
from odometry_replay import load_drive  # this directory's script
from scipy.optimize import minimize
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends.vineslam import PRIORS, VineSlam


def increments(spec, seq, prior: str) -> np.ndarray:
    """(K-1, 4, 4): the increments a ``vineslam`` filter on ``prior`` moves its particles by
    over the drive (:meth:`VineSlam.prior_increment`; the wheel prior's with the gyro)."""
    filt = VineSlam(prior=prior)
    filt.reset(spec)
    return np.array([filt.prior_increment(obs, t) for obs, t, _ in seq])[1:]


def fit_sigma(err: np.ndarray, d: np.ndarray, theta: np.ndarray) -> dict:
    """ML fit of sigma = floor + per_m d + per_rad theta to the errors ``err`` (N, k), each of
    its k columns N(0, sigma^2)."""

    def nll(p, keep):
        s = np.abs(p[0]) + np.abs(p[1]) * d[keep] + np.abs(p[2]) * theta[keep]
        return float(((err[keep] ** 2).sum(1) / (2 * s**2) + err.shape[1] * np.log(s)).sum())

    keep = np.ones(len(d), bool)
    p = np.array([err.std(), 0.0, 0.0])
    for _ in range(3):
        opts = {"maxiter": 4000, "xatol": 1e-10, "fatol": 1e-8}
        p = np.abs(minimize(nll, p + 1e-6, args=(keep,), method="Nelder-Mead", options=opts).x)
        s = p[0] + p[1] * d + p[2] * theta
        keep = (np.abs(err) < 4 * s[:, None]).all(1)
    g = [float(f"{x:.3g}") for x in p]
    return {"floor": g[0], "per_m": g[1], "per_rad": g[2], "kept": round(float(keep.mean()), 4)}


def summarise(name: str, inc: np.ndarray, truth: np.ndarray) -> dict:
    E = np.linalg.inv(truth) @ inc
    et, er = E[:, :3, 3], Rotation.from_matrix(E[:, :3, :3]).as_rotvec()
    d = np.linalg.norm(truth[:, :3, 3], axis=1)
    theta = np.linalg.norm(Rotation.from_matrix(truth[:, :3, :3]).as_rotvec(), axis=1)

    def mad(x):
        return 1.4826 * np.median(np.abs(x - np.median(x, axis=0)), axis=0)

    return {
        "prior": name,
        "scans": len(inc),
        "median_step_mm": round(1000 * float(np.median(d)), 1),
        "mad": {
            "trans_mm": np.round(1000 * mad(et), 3).tolist(),
            "rot_deg": np.round(np.degrees(mad(er)), 4).tolist(),
        },  # fmt: skip
        "fit": {
            "trans_xy_m": fit_sigma(et[:, :2], d, theta),
            "trans_z_m": fit_sigma(et[:, 2:], d, theta),
            "yaw_rad": fit_sigma(er[:, 2:], d, theta),
            "roll_pitch_rad": fit_sigma(er[:, :2], d, theta),
        },
    }


def main(argv=None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default="Ramp15")
    ap.add_argument("--laps", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cache", required=True, help="pickle of the drive (recorded if absent)")
    ap.add_argument("--priors", default="wheel,lidar", help="wheel, lidar, lidar-inertial")
    args = ap.parse_args(argv)
    spec, seq = load_drive(args.cache, args.scenario, args.laps, args.seed)
    gt = np.array([G for _, _, G in seq])
    truth = np.linalg.inv(gt[:-1]) @ gt[1:]
    rows = []
    for name in args.priors.split(","):
        if name not in PRIORS:
            raise SystemExit(f"--priors: {name!r} is not one of {', '.join(PRIORS)}")
        inc = increments(spec, seq, name)
        rows.append(summarise(name, inc[2:], truth[2:]))  # the first scans have no revolution
        print(json.dumps(rows[-1]), flush=True)
    return rows


if __name__ == "__main__":
    main()
