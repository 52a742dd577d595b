"""Check that a speed-up of the ``lidar`` front-end leaves its estimates unchanged.

Records the benchmark's drive once (``bench_lidar_odometry.record``: Static, RouteFollower,
seed 0) and caches it to a pickle; runs the front-ends over it and saves every scan's motion
T (``LidarOdometry._motion`` after each update, i.e. S(k-1) <- S(k)) and the reported pose;
with ``--against REF`` compares them with a saved run and prints the largest absolute
difference. Typical use, the old code first (e.g. on a ``git stash``-ed or checked-out tree):

    .venv/bin/python benchmarks/lidar_same_estimates.py --save /tmp/lidar_ref.npz
    .venv/bin/python benchmarks/lidar_same_estimates.py --against /tmp/lidar_ref.npz

Exit status 1 when a difference exceeds ``--tol`` (default 1e-9).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import pickle
import sys
import time

import numpy as np

from slamgym.evaluation.frontends import make_frontend


def load_sequence(path: str, scenario: str, steps: int):
    """(spec, [(obs, time), ...]), recorded once and cached at ``path``."""
    if os.path.exists(path):
        with open(path, "rb") as f:
            extr, fields, lidar, seq = pickle.load(f)
    else:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from bench_lidar_odometry import record

        spec, seq = record(scenario, steps)
        seq = [({k: v for k, v in obs.items() if k != "camera"}, t) for obs, t in seq]
        # the env's LiDAR model, only what ranges -> points reads (its ray caster won't pickle)
        full = spec.lidar_points.__self__.sensors.lidar
        lidar = object.__new__(type(full))
        for key in ("config", "directions", "column_times", "unit"):
            setattr(lidar, key, getattr(full, key))
        fields = {
            f.name: getattr(spec, f.name)
            for f in dataclasses.fields(spec)
            if f.name not in ("extrinsics", "lidar_points")
        }
        with open(path + ".part", "wb") as f:
            pickle.dump((spec.extrinsics, fields, lidar, seq), f)
        os.replace(path + ".part", path)
        extr = spec.extrinsics
    from slamgym.frontend import FrontendSpec

    spec = FrontendSpec(extrinsics=extr, lidar_points=lidar.points, **fields)
    return spec, seq


def run(name: str, spec, seq) -> dict[str, np.ndarray]:
    """Per-update motions (lidar front-ends), poses and CPU seconds of front-end ``name``."""
    fe = make_frontend(name)
    fe.reset(spec)
    motions, poses, cpu = [], [], []
    for obs, t in seq:
        c0 = time.process_time()
        pose = fe.update(obs, t)
        cpu.append(time.process_time() - c0)
        poses.append(np.array(pose, dtype=float))
        motion = getattr(fe, "_motion", None)
        if motion is None:
            motion = getattr(getattr(fe, "odometry", None), "_motion", np.eye(4))
        motions.append(np.array(motion, dtype=float))
    return {"motion": np.array(motions), "pose": np.array(poses), "cpu": np.array(cpu)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cache", default="/tmp/slamgym_lidar_seq.pkl", help="recorded sequence")
    ap.add_argument("--scenario", default="Static")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--frontends", default="lidar")
    ap.add_argument("--save", default=None, help="write the estimates here (.npz)")
    ap.add_argument("--against", default=None, help="compare with these saved estimates")
    ap.add_argument("--tol", type=float, default=1e-9)
    args = ap.parse_args(argv)
    spec, seq = load_sequence(args.cache, args.scenario, args.steps)
    out = {}
    for name in args.frontends.split(","):
        r = run(name, spec, seq)
        ms = r["cpu"][2:] * 1e3
        print(
            f"{name}: {len(seq)} updates, CPU median {np.median(ms):.1f} ms, "
            f"p95 {np.percentile(ms, 95):.1f} ms"
        )
        out.update({f"{name}/{k}": v for k, v in r.items()})
    if args.save:
        np.savez(args.save, **out)
    status = 0
    if args.against:
        ref = np.load(args.against)
        for key in out:
            if key.endswith("/cpu") or key not in ref:
                continue
            diff = float(np.abs(out[key] - ref[key]).max())
            bad = diff > args.tol
            status |= bad
            print(f"{key}: max abs difference {diff:.3e} ({'FAIL' if bad else 'ok'})")
    return int(status)


if __name__ == "__main__":
    sys.exit(main())
