"""Soak test: many env steps in one process, with memory and physics health sampled throughout.

Runs ``--steps`` env steps (100,000 by default) of each env in one long-lived env object, with
episodes reset as they end, the way a data-generation or training process runs:

* ``slam``: ``gym.make("slamgym/<scenario>-v0", laps=LAPS, camera=False)`` (the full 28,800-ray
  spinning VLP-16, IMU, encoders, the realistic profile) driven by the scripted
  :class:`~slamgym.agents.RouteFollower`; ``--laps`` (0.25) keeps episodes short so that
  resets are exercised too (a Static quarter lap is ~500 steps);
* ``navigate``: ``gym.make("slamgym/Navigate<scenario>-v0")`` driven by uniform random actions
  in [-1, 1] (the policy a PPO run starts from; episodes end on goal, collision or 300 steps).

Every ``--sample-every`` steps it records the process's resident memory (RSS: psutil when
installed, else ``/proc/self/statm``) and the Python heap traced by ``tracemalloc`` (started
before the env is built, so the baseline holds the env), each after a full ``gc.collect()``:
cyclic garbage the collector has not reached yet would otherwise look like a slow leak (the
first navigate soak, without it, grew 0.8 % traced and 0.15 % RSS that way; with it, by the
samples list's ~0.2 KB a sample). Growth is measured from the sample at
the end of the warm-up (``--warmup``, 10 % of the steps) to the last sample, as a fraction of
the warm-up sample; caches, JIT compilation and the first allocations settle in the warm-up.
Physics warnings are MuJoCo's ``data.warning[*].number`` counters, all warning types summed,
read before every reset (a reset clears them) and at the end; a ``PhysicsError`` is counted
too and the episode reset.

Limits: memory growth (RSS and tracemalloc) below ``--max-growth`` (5 %) and zero physics
warnings; the exit status is 1 when either fails. ``--out FILE.json`` or ``FILE.md`` writes the
figures (``.md``: a table for docs/performance.md). At the default size SlamEnv takes ~45 CPU
minutes (~27 ms a step with tracemalloc on, ~13 without), NavigateEnv ~4; on a busy 2-core
machine the whole run took 1 h 50 min (docs/performance.md). Run it in the background::

    MUJOCO_GL=egl nohup nice -n 19 .venv/bin/python benchmarks/soak.py --env both \\
        --out soak.json > soak.log 2>&1 &
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import sys
import time
import tracemalloc
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np

import slamgym  # noqa: F401  (registers the ids)
from slamgym.agents import RouteFollower
from slamgym.physics import PhysicsError

try:
    import psutil
except ImportError:  # the /proc fallback covers Linux without it
    psutil = None

PAGE = os.sysconf("SC_PAGE_SIZE")
N_WARNINGS = int(mujoco.mjtWarning.mjNWARNING)  # every warning type


_PROCESS = psutil.Process() if psutil is not None else None  # one: each new one is garbage


def rss_bytes() -> int:
    """Resident set size of this process."""
    if _PROCESS is not None:
        return int(_PROCESS.memory_info().rss)
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE


def warnings_now(env) -> int:
    """MuJoCo's warning counters of the env's data, every warning type summed."""
    number = env.unwrapped.sim.data.warning.number
    return int(np.sum(number[:N_WARNINGS]))


class SlamDriver:
    """The scripted route driver, remade for every episode (it reads the episode's draws)."""

    def __init__(self, env) -> None:
        self.env = env
        self.follower = None

    def reset(self) -> None:
        self.follower = RouteFollower(self.env.unwrapped)

    def act(self, obs, info):
        return self.follower.act(obs, info)


class RandomDriver:
    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)

    def reset(self) -> None:
        pass

    def act(self, obs, info):
        return self.rng.uniform(-1.0, 1.0, 2).astype(np.float32)


def make(kind: str, scenario: str, laps: float, seed: int):
    if kind == "slam":
        env = gym.make(f"slamgym/{scenario}-v0", laps=laps, camera=False)
        return env, SlamDriver(env)
    env = gym.make(f"slamgym/Navigate{scenario}-v0")
    return env, RandomDriver(seed)


def soak(kind, steps, warmup, every, scenario, laps, seed, trace=True) -> dict:
    """Run ``steps`` steps of one env; the figures as a dict."""
    if trace:
        tracemalloc.start()
    start_wall, start_cpu = time.perf_counter(), time.process_time()
    env, driver = make(kind, scenario, laps, seed)
    obs, info = env.reset(seed=seed)
    driver.reset()
    samples = []  # (step, wall s, rss bytes, traced bytes)
    warnings, errors, episodes = 0, 0, 1

    def sample(step: int) -> None:
        gc.collect()  # live memory only: garbage the collector has not reached yet is no leak
        traced = tracemalloc.get_traced_memory()[0]
        samples.append((step, time.perf_counter() - start_wall, rss_bytes(), traced))

    sample(0)
    for step in range(1, steps + 1):
        try:
            obs, _, terminated, truncated, info = env.step(driver.act(obs, info))
        except PhysicsError as exc:
            errors += 1
            print(f"{kind}: step {step}: {exc}", file=sys.stderr)
            terminated = True
        if terminated or truncated:
            warnings += warnings_now(env)
            obs, info = env.reset()
            driver.reset()
            episodes += 1
        if step % every == 0 or step == steps:
            sample(step)
            if step % (every * 10) == 0:
                _, _, rss, traced = samples[-1]
                print(f"{kind}: {step} steps, RSS {rss / 2**20:.1f} MiB, traced "
                      f"{traced / 2**20:.1f} MiB", file=sys.stderr, flush=True)  # fmt: skip
    warnings += warnings_now(env)
    wall, cpu = time.perf_counter() - start_wall, time.process_time() - start_cpu
    env.close()
    if trace:
        tracemalloc.stop()
    base = next(s for s in samples if s[0] >= warmup)
    last = samples[-1]
    after = [s for s in samples if s[0] >= warmup]
    return {
        "env": kind,
        "env_id": env.spec.id,
        "policy": "RouteFollower" if kind == "slam" else "uniform random",
        "steps": steps,
        "episodes": episodes,
        "warmup_steps": base[0],
        "wall_s": wall,
        "cpu_s": cpu,
        "steps_per_s": steps / (last[1] - samples[0][1]),  # stepping only, not the build
        "rss_start_mib": samples[0][2] / 2**20,
        "rss_warm_mib": base[2] / 2**20,
        "rss_end_mib": last[2] / 2**20,
        "rss_max_after_warmup_mib": max(s[2] for s in after) / 2**20,
        "rss_growth": last[2] / base[2] - 1.0,
        "traced_warm_mib": base[3] / 2**20,
        "traced_end_mib": last[3] / 2**20,
        "traced_growth": last[3] / base[3] - 1.0 if trace else None,
        "physics_warnings": warnings,
        "physics_errors": errors,
        "samples": [list(s) for s in samples],
    }


def verdict(result: dict, max_growth: float) -> list[str]:
    """The limits this run missed (empty: healthy)."""
    misses = []
    for key in ("rss_growth", "traced_growth"):
        if result[key] is not None and not result[key] < max_growth:
            misses.append(f"{result['env']}: {key} {result[key]:.2%} >= {max_growth:.0%}")
    if result["physics_warnings"] or result["physics_errors"]:
        misses.append(
            f"{result['env']}: {result['physics_warnings']} physics warnings, "
            f"{result['physics_errors']} PhysicsErrors; expected none"
        )
    return misses


def markdown(results: list[dict], command: str) -> str:
    lines = [
        f"`{command}`",
        "",
        "| env | steps | episodes | wall s | steps/s | RSS start / warm / end MiB | RSS growth "
        "| traced warm / end MiB | traced growth | physics warnings |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        lines.append(
            f"| {r['env_id']} ({r['policy']}) | {r['steps']:,} | {r['episodes']} | "
            f"{r['wall_s']:.0f} | {r['steps_per_s']:.0f} | {r['rss_start_mib']:.0f} / "
            f"{r['rss_warm_mib']:.0f} / {r['rss_end_mib']:.0f} | {r['rss_growth']:+.2%} | "
            + (
                f"{r['traced_warm_mib']:.1f} / {r['traced_end_mib']:.1f} | "
                f"{r['traced_growth']:+.2%} | "
                if r["traced_growth"] is not None
                else "off | off | "
            )
            + f"{r['physics_warnings'] + r['physics_errors']} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        description="Soak test: N env steps of SlamEnv and/or NavigateEnv with RSS, tracemalloc "
        "and MuJoCo warnings sampled; exits 1 when memory grows by --max-growth or more after "
        "the warm-up, or any physics warning fires."
    )
    ap.add_argument("--steps", type=int, default=100_000, help="env steps per env (100000)")
    ap.add_argument("--env", choices=("slam", "navigate", "both"), default="both")
    ap.add_argument("--scenario", default="Static", help="scenario name (Static)")
    ap.add_argument("--laps", type=float, default=0.25, help="SlamEnv episode length (0.25)")
    ap.add_argument("--warmup", type=float, default=0.1, help="warm-up fraction of steps (0.1)")
    ap.add_argument("--sample-every", type=int, default=0, help="steps between samples "
                    "(0: steps / 100)")  # fmt: skip
    ap.add_argument("--max-growth", type=float, default=0.05, help="memory limit (0.05 = 5 %%)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-tracemalloc", action="store_true", help="RSS only: tracemalloc "
                    "doubles SlamEnv's step time (its IMU allocates per sample)")  # fmt: skip
    ap.add_argument("--out", type=Path, help="write the figures to FILE.json or FILE.md")
    args = ap.parse_args(argv)
    if args.steps < 10:
        ap.error(f"--steps {args.steps}; expected at least 10")
    if not 0 <= args.warmup < 1:
        ap.error(f"--warmup {args.warmup}; expected a fraction in [0, 1)")
    if args.out is not None and args.out.suffix not in (".json", ".md"):
        ap.error(f"--out {args.out}; expected a .json or .md file")
    every = args.sample_every or max(1, args.steps // 100)
    warmup = int(args.warmup * args.steps)
    kinds = ("navigate", "slam") if args.env == "both" else (args.env,)  # the quick one first
    command = "python benchmarks/soak.py " + " ".join(sys.argv[1:] if argv is None else argv)
    results = []
    for kind in kinds:
        trace = not args.no_tracemalloc
        results.append(
            soak(kind, args.steps, warmup, every, args.scenario, args.laps, args.seed, trace)
        )
        table = markdown(results, command.strip())
        if args.out is not None:  # after each env, so a long run's first half is kept
            if args.out.suffix == ".md":
                args.out.write_text(table)
            else:
                doc = {"command": command.strip(), "max_growth": args.max_growth,
                       "results": results}  # fmt: skip
                args.out.write_text(json.dumps(doc, indent=1))
    print(table)
    misses = [m for r in results for m in verdict(r, args.max_growth)]
    for m in misses:
        print("FAIL:", m, file=sys.stderr)
    return 1 if misses else 0


if __name__ == "__main__":
    raise SystemExit(main())
