"""Recording overhead: the same episode simulated plainly and recorded to a bag, in one run.

Each repeat runs ``--seconds`` of ``--scenario`` (scripted teleop, seed 0, no camera) twice on
one env build: once plainly (``env.step`` + the driver) and once with a
:class:`~slamgym.rosbag.record.BagRecorder` writing every step to an MCAP bag in a temporary
folder, closing it and moving it into place (``finish``) inside the timed region. Plain and
recorded runs alternate, so a slow phase of a shared machine hits both. The env's construction
(the Embree scene) is outside the timing; the physics, the sensors and the driver are inside both.

Reports the median wall and CPU (``time.process_time``: user + system time of this process,
which other processes on a shared machine do not inflate) time of each, and the overhead
``recorded / plain - 1``; the target is <= 25 %. Pin it to one core for the figure:
``taskset -c 1 .venv/bin/python benchmarks/bench_record.py``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import slamgym  # noqa: F401  (registers the envs)
from slamgym.agents import RouteFollower
from slamgym.envs.scenarios import get_scenario
from slamgym.rosbag.record import BagRecorder


def _run(env, steps: int, out: Path | None) -> tuple[float, float]:
    """(wall, CPU) seconds of one ``steps``-step episode (recorded to ``out`` unless None)."""
    recorder = BagRecorder(env, out, {"benchmark": True}) if out is not None else None
    start, cpu = time.perf_counter(), time.process_time()
    if recorder is not None:
        recorder.start()
    obs, info = env.reset(seed=0)
    if recorder is not None:
        recorder.reset(obs, info)
    driver = RouteFollower(env.unwrapped)
    for _ in range(steps):
        obs, _, terminated, truncated, info = env.step(driver.act(obs, info))
        if recorder is not None:
            recorder.step(obs, info)
        if terminated or truncated:
            break
    if recorder is not None:
        recorder.finish()
    return time.perf_counter() - start, time.process_time() - cpu


def bench_record(scenario: str, seconds: float, repeats: int) -> dict:
    spec = get_scenario(scenario)
    steps = round(seconds / 0.1)
    env = gym.make(spec.env_id, laps=10.0, max_episode_steps=10 * steps)
    plain, recorded, sizes = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        _run(env, 5, None)  # warm-up: caches, lazy imports
        for i in range(repeats):
            plain.append(_run(env, steps, None))
            out = Path(tmp) / f"bag{i}"
            recorded.append(_run(env, steps, out))
            sizes.append(sum(f.stat().st_size for f in out.iterdir()))
            shutil.rmtree(out)
    env.close()
    out = {"scenario": spec.name, "sim_seconds": steps * 0.1, "repeats": repeats}
    for k, clock in enumerate(("wall", "cpu")):
        p = float(np.median([x[k] for x in plain]))
        r = float(np.median([x[k] for x in recorded]))
        out[clock] = {
            "plain_s": [x[k] for x in plain],
            "recorded_s": [x[k] for x in recorded],
            "plain_median_s": p,
            "recorded_median_s": r,
            "overhead_pct": 100.0 * (r / p - 1.0),
            "record_ms_per_scan": 1e3 * (r - p) / steps,
        }
    out["bag_mb"] = float(np.median(sizes)) / 1e6
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="Static")
    parser.add_argument("--seconds", type=float, default=20.0, help="sim seconds per run (20)")
    parser.add_argument("--repeats", type=int, default=5, help="runs of each kind; medians (5)")
    parser.add_argument("--json", help="also write the result here")
    args = parser.parse_args()
    res = bench_record(args.scenario, args.seconds, args.repeats)
    print(
        f"{res['scenario']}: {res['sim_seconds']:.0f} s simulated, {res['repeats']} repeats, "
        f"bag {res['bag_mb']:.0f} MB"
    )
    for clock in ("wall", "cpu"):
        c = res[clock]
        print(
            f"  {clock:<4} plain median {c['plain_median_s']:.2f} s "
            f"{[round(x, 2) for x in c['plain_s']]}\n"
            f"       recorded median {c['recorded_median_s']:.2f} s "
            f"{[round(x, 2) for x in c['recorded_s']]}\n"
            f"       overhead {c['overhead_pct']:+.1f} % ({c['record_ms_per_scan']:.2f} ms per "
            "scan), target <= 25 %"
        )
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
