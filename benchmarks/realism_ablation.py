"""What each realism effect contributes: KISS-ICP and wheel odometry with each effect off in turn.

    python benchmarks/realism_ablation.py --scenario Static --laps 1 --out ablation.md
    python benchmarks/realism_ablation.py --seeds 0,1,2 --only realistic,ideal,realistic-floor

Every profile drives the same route with the same seed; the unit's draws come from their own
stream (``slamgym.realism.unit_rng``), so switching one effect off leaves the others' values
as they were. Rows: ``realistic``, ``ideal``, and ``realistic`` without one effect. Columns:
KISS-ICP ATE (m), RTE (%) and RRE (°/m) at Δ = 10 m; wheel odometry RTE (%) at Δ = 1 m. With
``--seeds`` every profile runs on each seed (another unit, start and people: the seeded
variation), and the table adds the spread over the seeds and each effect's paired difference,
which tells an effect's contribution from a seed's chance. The table (and its ``.json``) is
written to ``--out`` as each run finishes.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import fields
from pathlib import Path

import numpy as np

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


COLUMNS = (  # (key, header, format)
    ("kiss_ate_m", "KISS-ICP ATE m", ".3f"),
    ("kiss_rte_pct", "RTE % (10 m)", ".2f"),
    ("kiss_rre_deg_per_m", "RRE °/m (10 m)", ".3f"),
    ("wheel_rte_1m_pct", "wheel RTE % (1 m)", ".2f"),
)


def table(rows: list[dict], scenario: str, laps: float, seeds: list[int]) -> str:
    """Markdown: every run; with several seeds also the mean ± std over them per profile, and
    each profile's difference from ``realistic`` on the same seed (mean, and min … max)."""
    head = "| " + " | ".join(h for _, h, _ in COLUMNS) + " |"
    rule = "|---" * (len(COLUMNS) + 2) + "|"
    lines = [
        f"Realism ablation: {scenario}, {laps:g} lap(s), seeds {', '.join(map(str, seeds))} "
        "(`python benchmarks/realism_ablation.py`)",
        "",
        "| profile | seed " + head,
        rule,
    ]
    for r in rows:
        values = " | ".join(f"{r[k]:{f}}" for k, _, f in COLUMNS)
        lines.append(f"| {r['profile']} | {r['seed']} | {values} |")
    if len({r["seed"] for r in rows}) < 2:
        return "\n".join(lines) + "\n"
    by_profile: dict[str, dict[int, dict]] = {}
    for r in rows:
        by_profile.setdefault(r["profile"], {})[r["seed"]] = r
    lines += ["", "Mean ± standard deviation over the seeds:", "", "| profile | n " + head, rule]
    for name, runs in by_profile.items():
        cells = []
        for k, _, f in COLUMNS:
            v = np.array([r[k] for r in runs.values()])
            cells.append(f"{v.mean():{f}} ± {v.std(ddof=1):{f}}" if len(v) > 1 else f"{v[0]:{f}}")
        lines.append(f"| {name} | {len(runs)} | " + " | ".join(cells) + " |")
    base = by_profile.get("realistic")
    if base:
        lines += [
            "",
            "Each profile minus `realistic` on the same seed: mean (min … max over the seeds):",
            "",
            "| profile | n " + head,
            rule,
        ]
        for name, runs in by_profile.items():
            common = sorted(set(runs) & set(base))
            if name == "realistic" or not common:
                continue
            cells = []
            for k, _, f in COLUMNS:
                d = np.array([runs[s][k] - base[s][k] for s in common])
                cells.append(f"{d.mean():+{f}} ({d.min():+{f}} … {d.max():+{f}})")
            lines.append(f"| {name} | {len(common)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def parse_seeds(text: str) -> list[int]:
    try:
        seeds = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise SystemExit(
            f"--seeds {text!r}: expected comma-separated integers, e.g. 0,1,2"
        ) from None
    if not seeds or len(set(seeds)) != len(seeds):
        raise SystemExit(f"--seeds {text!r}: expected one or more distinct integers")
    return seeds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="Static")
    parser.add_argument("--laps", type=float, default=1.0)
    parser.add_argument("--seed", type=int, default=0, help="the run's seed (0)")
    parser.add_argument(
        "--seeds", help="comma-separated seeds instead of --seed: every profile on each, with "
        "the mean ± std over them and each effect's paired difference from realistic",
    )  # fmt: skip
    parser.add_argument("--out", default="realism_ablation.md")
    parser.add_argument("--only", help="comma-separated profile names to run (default: all)")
    args = parser.parse_args()
    seeds = parse_seeds(args.seeds) if args.seeds else [args.seed]
    chosen = profiles()
    if args.only:
        wanted = args.only.split(",")
        unknown = sorted(set(wanted) - {p.name for p in chosen})
        if unknown:
            raise SystemExit(
                f"--only: unknown profile(s) {', '.join(unknown)}; expected some of "
                f"{', '.join(p.name for p in chosen)}"
            )
        chosen = [p for p in chosen if p.name in wanted]
    rows = []
    out = Path(args.out)
    for seed in seeds:  # seed by seed: a stopped run still has whole seeds to compare
        for profile in chosen:
            row = run(profile, args.scenario, args.laps, seed)
            rows.append({"seed": seed, **row})
            out.write_text(table(rows, args.scenario, args.laps, seeds))
            out.with_suffix(".json").write_text(json.dumps(rows, indent=2))
            print(table(rows[-1:], args.scenario, args.laps, [seed]).splitlines()[4], flush=True)


if __name__ == "__main__":
    main()
