"""Per-scan time of front-ends (LiDAR odometries, KISS-ICP, vineslam) on the same recorded scans.

Records ``--steps`` observations of ``slamgym/<scenario>-v0`` driven by the RouteFollower
(env time is not measured), then feeds the same sequence to each front-end in turn and times
every ``update`` with ``time.perf_counter`` (wall) and ``time.process_time`` (this process's
CPU time: on a shared machine the wall time also counts other processes' turns). The first
two updates (reset observation, first scan) are left out. Any registered front-end can be
timed; ``vineslam`` (its ``lidar`` prior's update included) and ``vineslam-wheel`` too. Run
pinned to one core:

    taskset -c 1 .venv/bin/python benchmarks/bench_lidar_odometry.py --steps 300
    taskset -c 0 .venv/bin/python benchmarks/bench_lidar_odometry.py --steps 300 \
        --frontends vineslam,vineslam-wheel

Prints a table (median and 95th percentile ms per scan) and, with ``--json PATH``, writes it.
"""

from __future__ import annotations

import argparse
import json
import time

import gymnasium as gym
import numpy as np

import slamgym  # noqa: F401  (registers the envs)
from slamgym.agents import RouteFollower
from slamgym.evaluation.frontends import FrontendSpec, make_frontend


def record(scenario: str, steps: int, seed: int = 0):
    """(spec, [(obs, time), ...]) of a RouteFollower drive."""
    env = gym.make(f"slamgym/{scenario}-v0")
    obs, info = env.reset(seed=seed)
    spec = FrontendSpec.from_env(env)
    driver = RouteFollower(env.unwrapped)
    seq = [(obs, info["time"])]
    for _ in range(steps):
        obs, _, term, trunc, info = env.step(driver.act(obs, info))
        seq.append((obs, info["time"]))
        if term or trunc:
            break
    return spec, seq


def time_frontend(name: str, spec, seq) -> dict:
    fe = make_frontend(name)
    fe.reset(spec)
    wall, cpu = [], []
    for obs, t in seq:
        w0, c0 = time.perf_counter(), time.process_time()
        fe.update(obs, t)
        wall.append(time.perf_counter() - w0)
        cpu.append(time.process_time() - c0)
    out = {}
    for key, samples in (("wall", wall[2:]), ("cpu", cpu[2:])):
        ms = np.asarray(samples) * 1e3
        out[f"{key}_median_ms"] = float(np.median(ms))
        out[f"{key}_p95_ms"] = float(np.percentile(ms, 95))
    out["scans"] = len(wall) - 2
    return out


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenario", default="Static", help="slamgym scenario (Static, ...)")
    ap.add_argument("--steps", type=int, default=300, help="scans recorded (0.1 s each)")
    ap.add_argument(
        "--frontends",
        default="lidar,lidar-inertial,kiss-icp",
        help="comma-separated registered front-ends (e.g. vineslam,vineslam-wheel)",
    )
    ap.add_argument("--json", default=None, help="write the table here")
    args = ap.parse_args(argv)
    if args.steps < 3:
        ap.error(f"--steps must be >= 3, got {args.steps}")
    spec, seq = record(args.scenario, args.steps)
    table = {name: time_frontend(name, spec, seq) for name in args.frontends.split(",")}
    print(f"{args.scenario}, {len(seq) - 2} scans; ms per scan")
    print(f"{'front-end':16s} {'wall med':>9s} {'wall p95':>9s} {'cpu med':>9s} {'cpu p95':>9s}")
    for name, r in table.items():
        print(
            f"{name:16s} {r['wall_median_ms']:9.1f} {r['wall_p95_ms']:9.1f} "
            f"{r['cpu_median_ms']:9.1f} {r['cpu_p95_ms']:9.1f}"
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"scenario": args.scenario, "results": table}, f, indent=2)
    return table


if __name__ == "__main__":
    main()
