"""``slamgym bench``: the front-ends on the scenarios, Tables 4.1 / 4.2 and their files."""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from slamgym.cli.args import (
    add_frontends,
    add_laps_and_seed,
    add_profile,
    add_scenarios,
    seed_list,
    would_overwrite,
)


def add_parser(sub) -> None:
    p = sub.add_parser(
        "bench",
        help="run SLAM front-ends on the scenarios and print Table 4.1/4.2-style results",
        description="Drive every scenario with the scripted teleop, feed every front-end from "
        "the same simulation, score ATE / RTE / RRE like the seed's evaluation tool (evo) at "
        "Δ = 10 m (Table 4.1) and Δ = 1 m (Table 4.2), and write results.json/.csv/.md, TUM "
        "trajectories, the resolved configuration and PNG plots to --out. With several --seeds "
        "(each seed is another run: start pose, driver, people, robot unit, noise), results.md "
        "and results.json also hold each cell's mean, standard deviation, min/max and 95 % "
        "confidence interval, the spread of each system and paired comparisons (seeds won, "
        "Wilcoxon signed-rank p), with a box plot per scenario.",
    )
    add_scenarios(p)
    add_frontends(p)
    add_laps_and_seed(p)
    add_profile(p)
    p.add_argument("--out", default="bench_results", help="output folder (bench_results)")
    p.add_argument(
        "--workers", type=int, default=os.cpu_count() or 1, help="parallel scenarios (all cores)"
    )
    p.add_argument("--force", action="store_true", help="overwrite results already in --out")
    p.add_argument(
        "--seeds",
        type=seed_list,
        help="comma-separated seeds: the grid's seed axis (overrides --seed); records get 'seed'",
    )
    p.add_argument(
        "--ray",
        nargs="?",
        const="local",
        metavar="ADDRESS",
        help="run the scenario x seed grid as Ray tasks: a local Ray without ADDRESS (or the "
        "cluster in $RAY_ADDRESS), 'auto' or 'ray://host:10001' for a cluster (extra 'ray')",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from slamgym.evaluation.bench import BenchConfig, format_tables, run_bench

    out = Path(args.out)
    if would_overwrite(out / "results.json", args.force):
        return 1
    config = BenchConfig(
        scenarios=tuple(args.scenarios),
        frontends=tuple(args.frontends),
        laps=args.laps,
        seed=args.seed,
        workers=args.workers,
        out=str(out),
        seeds=tuple(args.seeds or ()),
        ray=args.ray,
        profile=args.profile,
    )
    start = time.perf_counter()
    results = run_bench(config)
    wall = time.perf_counter() - start
    records = [r for res in results for r in res["records"]]
    print("\n" + format_tables(records))
    if len(config.seed_list) > 1:
        print(f"\nstatistics over the seeds: {out}/results.md, box plots in {out}/<scenario>/")
    sim = sum(res["sim_seconds"] for res in results)
    print(
        f"\n{sim:.0f} s simulated in {wall:.0f} s wall with {config.workers} worker(s); "
        f"results in {out}/"
    )
    return 0
