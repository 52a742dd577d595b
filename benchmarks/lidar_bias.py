"""Where the ``lidar`` odometry's forward bias on straights comes from (docs/lego_loam.md).

Records ``--steps`` scans of a RouteFollower drive (Static by default) with the ground truth,
keeps the pairs of consecutive scans on straights (|yaw rate| < 0.02 rad/s, speed > 0.3 m/s), and
for each pair:

* feeds the *true* scan-to-scan motion T as the guess and as the deskew motion, associates the
  features exactly as ``lidar`` does, and writes down, per match, the forward displacement dx
  that would zero its residual alone (edges: along x projected off the line; planes: the floor
  says nothing about x): a match with dx != 0 at the true motion pulls the estimate;
* runs ``LidarOdometry.register`` from the true motion and records the estimated minus the true
  forward step (where the solver goes from the right answer);
* runs the odometry as it runs (its own constant-velocity guess) over the whole drive and
  reports reported / true forward distance on the straights.

The per-match dx are tagged by ring, height in the scan frame and range, and summarised as
weighted means (the LM's Huber weights at the true motion), so a group that moves with the
sensor shows as a mean dx < 0 (pulling towards no motion). Run:

    nice -n 10 .venv/bin/python benchmarks/lidar_bias.py --steps 250 --json /tmp/bias.json

``--seed`` picks the episode, ``--without floor`` (any ``Realism.without`` effect) turns one
effect of the profile off, e.g. the uneven floor (docs/lego_loam.md, "On the uneven floor").
"""

from __future__ import annotations

import argparse
import json
import pickle
from dataclasses import replace
from pathlib import Path

import gymnasium as gym
import numpy as np

import slamgym  # noqa: F401  (registers the envs)
from slamgym.agents import RouteFollower
from slamgym.evaluation.frontends import FrontendSpec, make_frontend
from slamgym.evaluation.frontends.loam import optimization as opt
from slamgym.evaluation.frontends.loam.association import match_edges
from slamgym.evaluation.frontends.loam.deskew import constant_motion
from slamgym.evaluation.frontends.loam.projection import project
from slamgym.realism import realism_profile

HEIGHT_BINS = np.array([-1.0, -0.6, -0.2, 0.2, 1.0, 2.0, 5.0])  # m, scan frame
RANGE_BINS = np.array([0.0, 3.0, 6.0, 10.0, 15.0, 25.0, 100.0])  # m


def record(scenario: str, steps: int, profile: str, seed: int = 0):
    env = gym.make(f"slamgym/{scenario}-v0", profile=profile)
    obs, info = env.reset(seed=seed)
    spec = FrontendSpec.from_env(env)
    driver = RouteFollower(env.unwrapped)
    seq = [(obs, info["time"], info["ground_truth"]["pose"].copy())]
    for _ in range(steps):
        obs, _, term, trunc, info = env.step(driver.act(obs, info))
        seq.append((obs, info["time"], info["ground_truth"]["pose"].copy()))
        if term or trunc:
            break
    env.close()
    return spec, seq


def scan_motions(spec, seq) -> np.ndarray:
    """True S(k-1) <- S(k) (scan frame: base_link axes at the LiDAR origin) per step."""
    E = np.eye(4)
    E[:3, 3] = spec.extrinsics["lidar"][:3, 3]
    S = [G @ E for _, _, G in seq]
    return np.array([np.eye(4)] + [np.linalg.inv(a) @ b for a, b in zip(S[:-1], S[1:])])


def straights(spec, seq, motions) -> np.ndarray:
    dt = spec.lidar_period
    yaw = np.array([opt.from_matrix(T)[opt.YAW] for T in motions]) / dt
    speed = np.linalg.norm(motions[:, :3, 3], axis=1) / dt
    return (np.abs(yaw) < 0.02) & (speed > 0.3)


def implied_dx(fe, image, feats, prev, T):
    """Per edge match at the true motion T: (dx, ring, height, range, weight)."""
    edges, _ = prev
    xyz, frac, rows = fe._points(image, feats.sharp)
    sp = constant_motion(xyz, frac, T)
    q = sp @ T[:3, :3].T + T[:3, 3]
    up = np.array([0.0, 0.0, 1.0])
    m = match_edges(
        edges, q, fe.params["max_match_m"], up=up, max_spread=fe.params["edge_spread_m"]
    )
    r = q[m.index] - m.point
    u = m.direction
    P = np.eye(3)[None] - u[:, :, None] * u[:, None, :]
    Pr = np.einsum("nij,nj->ni", P, r)
    Px = P[:, :, 0]  # P e_x
    dx = -np.einsum("ni,ni->n", Pr, Px) / np.maximum(np.einsum("ni,ni->n", Px, Px), 1e-9)
    e = np.linalg.norm(Pr, axis=1)
    w = np.where(e <= fe.params["huber_m"], 1.0, fe.params["huber_m"] / np.maximum(e, 1e-12))
    pts = sp[m.index]
    return dx, rows[m.index], pts[:, 2], np.linalg.norm(pts, axis=1), w


def summarise(values, tags, weights, edges) -> list[dict]:
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (tags >= lo) & (tags < hi)
        if sel.sum() < 5:
            continue
        v, w = values[sel], weights[sel]
        out.append(
            {
                "bin": [float(lo), float(hi)],
                "n": int(sel.sum()),
                "mean_dx_mm": float(1e3 * np.sum(w * v) / np.sum(w)),
                "median_dx_mm": float(1e3 * np.median(v)),
            }
        )
    return out


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenario", default="Static")
    ap.add_argument("--steps", type=int, default=250)
    ap.add_argument("--seed", type=int, default=0, help="the episode's seed")
    ap.add_argument("--profile", default="realistic")
    ap.add_argument(
        "--without", default=None, help="a realism effect to turn off, e.g. floor (level floor)"
    )
    ap.add_argument("--json", default=None)
    ap.add_argument("--options", default="{}", help="lidar's keyword arguments, JSON")
    ap.add_argument("--cache", default=None, help="pickle of the recorded drive (made if absent)")
    args = ap.parse_args(argv)
    label = args.profile + (f" without {args.without}" if args.without else "")
    if args.without:
        args.profile = realism_profile(args.profile).without(args.without)
    if args.cache and Path(args.cache).exists():
        spec, seq = pickle.loads(Path(args.cache).read_bytes())
    else:
        spec, seq = record(args.scenario, args.steps, args.profile, args.seed)
        if args.cache:
            Path(args.cache).write_bytes(pickle.dumps((replace(spec, lidar_points=None), seq)))
    if spec.lidar_points is None:  # not pickled: the env's conversion
        env = gym.make(f"slamgym/{args.scenario}-v0", profile=args.profile)
        env.reset(seed=args.seed)
        spec = replace(spec, lidar_points=FrontendSpec.from_env(env).lidar_points)
    motions = scan_motions(spec, seq)
    on = straights(spec, seq, motions)

    options = json.loads(args.options)
    fe = make_frontend("lidar", **options)
    fe.reset(spec)
    R_mount = spec.extrinsics["lidar"][:3, :3]
    prev, cols = None, {k: [] for k in ("dx", "ring", "z", "range", "w")}
    solver = []
    for k, (obs, _, _) in enumerate(seq):
        pts, times, rings = spec.lidar_points(obs["lidar"])
        if len(pts) == 0:
            continue
        image = project(pts, times, rings, spec.lidar_rings, spec.lidar_columns,
                        spec.lidar_period, R_mount)  # fmt: skip
        feats = fe.features(image)
        T = motions[k]
        if prev is not None and on[k] and on[k - 1]:
            for key, v in zip(cols, implied_dx(fe, image, feats, prev, T)):
                cols[key].append(v)
            est = fe.register(image, feats, prev, T.copy(), constant_motion)
            solver.append((est[0, 3] - T[0, 3], T[0, 3]))
        prev = fe._map(image, feats, T, constant_motion)
    c = {k: np.concatenate(v) if v else np.zeros(0) for k, v in cols.items()}
    solver = np.array(solver).reshape(-1, 2)

    # the odometry as it runs
    fe = make_frontend("lidar", **options)
    fe.reset(spec)
    est = [fe.update(obs, t) for obs, t, _ in seq]
    # forward (base_link x) component of each step, estimated and true, on the straights
    est_dx = np.array([0.0] + [(np.linalg.inv(a) @ b)[0, 3] for a, b in zip(est[:-1], est[1:])])
    gts = [G for _, _, G in seq]
    true_dx = np.array([0.0] + [(np.linalg.inv(a) @ b)[0, 3] for a, b in zip(gts[:-1], gts[1:])])
    report = {
        "scenario": args.scenario,
        "profile": label,
        "seed": args.seed,
        "options": options,
        "pairs_on_straights": int(len(solver)),
        "edge_matches": int(len(c["dx"])),
        "mean_dx_mm_all": float(1e3 * np.sum(c["w"] * c["dx"]) / max(np.sum(c["w"]), 1e-12)),
        "by_ring": summarise(c["dx"], c["ring"], c["w"], np.arange(17) - 0.5),
        "by_height_m": summarise(c["dx"], c["z"], c["w"], HEIGHT_BINS),
        "by_range_m": summarise(c["dx"], c["range"], c["w"], RANGE_BINS),
        "solver_from_truth_mean_mm": float(1e3 * solver[:, 0].mean()) if len(solver) else None,
        "solver_from_truth_pct": float(100 * solver[:, 0].sum() / solver[:, 1].sum())
        if len(solver)
        else None,
        "odometry_distance_ratio_on_straights": float(est_dx[on].sum() / true_dx[on].sum()),
    }
    print(json.dumps(report, indent=1))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=1)
    return report


if __name__ == "__main__":
    main()
