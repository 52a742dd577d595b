"""What ``--rerun`` costs: the viewer's time per step against the step's own, and the file size.

Drives ``--scenario`` for ``--seconds`` of sim time with the RouteFollower and the
``--frontends`` attached (SlamEvaluation), logging every observation to a :class:`RerunLog`
saved to an .rrd file (``--every``: one scan in N). Each step is timed in two parts,
``env.step`` (the simulation and the front-ends) and ``RerunLog.log``, in wall time
(``time.perf_counter``) and in this process's CPU time (``time.process_time``, all threads);
their ratio is the overhead, measured in the same run so that the machine's load is the same
for both. Rerun encodes and writes in background threads: their CPU time lands in whichever
part is running then, mostly ``env.step`` (the longer), so the CPU ratio is a lower bound; on a
loaded machine the wall time of a log call is mostly waiting for a core (the first call after a
step: ~6 ms wall for ~0.5 ms of the thread's CPU time), so the wall ratio is an upper bound.
``--frontends ''`` runs the simulation alone (as ``slamgym drive``). Prints the medians and
totals, the overhead and the file's size per simulated second:

    MUJOCO_GL=egl .venv/bin/python benchmarks/bench_viewer.py --seconds 20
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time

import numpy as np

import slamgym  # noqa: F401  (registers the envs)
from slamgym.agents import RouteFollower
from slamgym.agents.episode import make_route_env
from slamgym.evaluation.viewer import DEFAULT_EVERY, RerunLog
from slamgym.evaluation.wrappers import SlamEvaluation


def bench_viewer(scenario: str, seconds: float, frontends: list[str], every: int) -> dict:
    env = make_route_env(scenario, laps=2.0)
    if frontends:
        env = SlamEvaluation(env, frontends)
    step_s, log_s, step_cpu, log_cpu = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "run.rrd")
        with RerunLog(path, every=every) as viewer:
            viewer.attach(env)
            obs, info = env.reset(seed=0)
            viewer.log(obs, info)
            follower = RouteFollower(env.unwrapped)
            while info["time"] < seconds:
                start, cpu = time.perf_counter(), time.process_time()
                obs, _, terminated, truncated, info = env.step(follower.act(obs, info))
                mid, mid_cpu = time.perf_counter(), time.process_time()
                viewer.log(obs, info)
                log_s.append(time.perf_counter() - mid)
                log_cpu.append(time.process_time() - mid_cpu)
                step_s.append(mid - start)
                step_cpu.append(mid_cpu - cpu)
                if terminated or truncated:
                    break
            close, close_cpu = time.perf_counter(), time.process_time()
        log_s[-1] += time.perf_counter() - close  # the final flush counts too
        log_cpu[-1] += time.process_time() - close_cpu
        size = os.path.getsize(path)
    env.close()
    sim = float(info["time"])
    return {
        "scenario": scenario,
        "frontends": frontends,
        "every": every,
        "steps": len(step_s),
        "sim_seconds": sim,
        "scans_logged": viewer.scans,
        "step_ms_median": 1e3 * float(np.median(step_s)),
        "log_ms_median": 1e3 * float(np.median(log_s)),
        "step_s_total": float(np.sum(step_s)),
        "log_s_total": float(np.sum(log_s)),
        "overhead_wall": float(np.sum(log_s) / np.sum(step_s)),
        "step_cpu_s_total": float(np.sum(step_cpu)),
        "log_cpu_s_total": float(np.sum(log_cpu)),
        "overhead_cpu": float(np.sum(log_cpu) / np.sum(step_cpu)),
        "load_average": os.getloadavg()[0],
        "rrd_bytes": size,
        "rrd_kb_per_sim_second": size / 1e3 / sim,
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default="Static")
    p.add_argument("--seconds", type=float, default=20.0, help="sim seconds (20)")
    p.add_argument("--frontends", default="", help="comma-separated front-ends ('': none)")
    p.add_argument("--every", type=int, default=DEFAULT_EVERY, help="one scan in N (10)")
    p.add_argument("--json", help="also write the result here")
    args = p.parse_args()
    names = [n for n in args.frontends.split(",") if n]
    r = bench_viewer(args.scenario, args.seconds, names, args.every)
    print(
        f"{r['scenario']}, front-ends {names or 'none'}: {r['steps']} steps, "
        f"{r['sim_seconds']:.1f} s simulated, {r['scans_logged']} scans logged (every "
        f"{r['every']})\n"
        f"  env.step   median {r['step_ms_median']:7.2f} ms, total {r['step_s_total']:.2f} s "
        f"wall, {r['step_cpu_s_total']:.2f} s CPU\n"
        f"  viewer.log median {r['log_ms_median']:7.2f} ms, total {r['log_s_total']:.2f} s "
        f"wall, {r['log_cpu_s_total']:.2f} s CPU\n"
        f"  overhead   {100 * r['overhead_wall']:.1f} % of the step's wall time, "
        f"{100 * r['overhead_cpu']:.1f} % of its CPU time (load average {r['load_average']:.1f})\n"
        f"  .rrd       {r['rrd_bytes'] / 1e6:.2f} MB, {r['rrd_kb_per_sim_second']:.0f} kB per "
        "simulated second"
    )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(r, f, indent=2)


if __name__ == "__main__":
    main()
