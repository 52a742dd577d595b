"""What each realism effect contributes: KISS-ICP and wheel odometry with each effect off in turn.

    python benchmarks/realism_ablation.py --scenario Static --laps 1 --out ablation.md

Every run drives the same route with the same seed; the unit's draws come from their own
stream (``slamgym.realism.unit_rng``), so switching one effect off leaves the others' values
as they were. Rows: ``realistic``, ``ideal``, and ``realistic`` without one effect. Columns:
KISS-ICP ATE (m), RTE (%) and RRE (°/m) at Δ = 10 m; wheel odometry RTE (%) at Δ = 1 m. The
table is written to ``--out`` as each run finishes.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import fields
from pathlib import Path

from slamgym.agents.episode import run_route_episode
from slamgym.evaluation.frontends import make_frontend
from slamgym.evaluation.wrappers import SlamEvaluation
from slamgym.realism import Realism


def effects() -> list[str]:
    """The LiDAR effects the realistic profile turns on, one by one, then the tyres, the IMU
    and the floor."""
    real, ideal = Realism.realistic().lidar, Realism.ideal().lidar
    on = [f.name for f in fields(real) if getattr(real, f.name) != getattr(ideal, f.name)]
    return [f"lidar.{name}" for name in on] + ["tyres", "imu", "floor"]


def profiles() -> list[Realism]:
    real = Realism.realistic()
    # every LiDAR effect off at once too: what the LiDAR model contributes as a whole
    return [real, Realism.ideal(), real.without("lidar"), *(real.without(e) for e in effects())]


def run(profile: Realism, scenario: str, laps: float, seed: int) -> dict:
    def evaluate(env):
        fes = {"kiss-icp": make_frontend("kiss-icp"), "wheel": make_frontend("wheel")}
        return SlamEvaluation(env, fes, delta_m=10.0)

    wall = time.perf_counter()
    ep = run_route_episode(
        scenario, laps, seed, env_kwargs={"profile": profile}, wrap=evaluate, progress=True,
        desc=profile.name,
    )  # fmt: skip
    ten, one = ep.env.score(10.0), ep.env.score(1.0)
    return {
        "profile": profile.name,
        "kiss_ate_m": ten["kiss-icp"]["ate_m"],
        "kiss_rte_pct": ten["kiss-icp"]["rte_pct"],
        "kiss_rre_deg_per_m": ten["kiss-icp"]["rre_deg_per_m"],
        "wheel_rte_1m_pct": one["wheel"]["rte_pct"],
        "wheel_ate_m": ten["wheel"]["ate_m"],
        "distance_m": ten["kiss-icp"]["distance_m"],
        "wall_s": time.perf_counter() - wall,
    }


def table(rows: list[dict], scenario: str, laps: float, seed: int) -> str:
    lines = [
        f"Realism ablation: {scenario}, {laps:g} lap(s), seed {seed} "
        "(`python benchmarks/realism_ablation.py`)",
        "",
        "| profile | KISS-ICP ATE m | RTE % (10 m) | RRE °/m (10 m) | wheel RTE % (1 m) |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['profile']} | {r['kiss_ate_m']:.3f} | {r['kiss_rte_pct']:.2f} | "
            f"{r['kiss_rre_deg_per_m']:.3f} | {r['wheel_rte_1m_pct']:.2f} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="Static")
    parser.add_argument("--laps", type=float, default=1.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="realism_ablation.md")
    parser.add_argument("--only", help="comma-separated profile names to run (default: all)")
    args = parser.parse_args()
    wanted = set(args.only.split(",")) if args.only else None
    rows = []
    out = Path(args.out)
    for profile in profiles():
        if wanted and profile.name not in wanted:
            continue
        rows.append(run(profile, args.scenario, args.laps, args.seed))
        out.write_text(table(rows, args.scenario, args.laps, args.seed))
        out.with_suffix(".json").write_text(json.dumps(rows, indent=2))
        print(table(rows[-1:], args.scenario, args.laps, args.seed).splitlines()[-1], flush=True)


if __name__ == "__main__":
    main()
