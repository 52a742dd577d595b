"""``slamgym bench``: the front-ends on the scenarios, Tables 4.1 / 4.2 and their files."""

from __future__ import annotations

import argparse
import os
import signal
import sys
import time
from pathlib import Path

from slamgym.cli.args import (
    add_frontends,
    add_laps_and_seed,
    add_profile,
    add_rerun,
    add_scenarios,
    add_variation,
    open_viewer,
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
        "Wilcoxon signed-rank p), with a box plot per scenario. Each (scenario, seed) run is "
        "saved to --out/runs/ the moment it finishes; an interrupted or killed bench continues "
        "with --resume. --sweep NAME=V1,V2 adds a scenario condition as the grid's third axis "
        "and writes the errors against it (sweep tables, sweep_*.png).",
    )
    add_scenarios(p)
    add_frontends(p)
    add_laps_and_seed(p)
    add_profile(p)
    add_variation(p)
    p.add_argument("--out", default="bench_results", help="output folder (bench_results)")
    p.add_argument(
        "--workers", type=int, default=os.cpu_count() or 1, help="parallel scenarios (all cores)"
    )
    again = p.add_mutually_exclusive_group()
    again.add_argument(
        "--force", action="store_true", help="overwrite results and runs already in --out"
    )
    again.add_argument(
        "--resume",
        action="store_true",
        help="keep the runs already finished in --out/runs/ (run with the same --frontends, "
        "--laps, --profile, --variation and --sweep), run the rest, and write the tables from all "
        "of them",
    )
    p.add_argument(
        "--seeds",
        type=seed_list,
        help="comma-separated seeds: the grid's seed axis (overrides --seed); records get 'seed'",
    )
    p.add_argument(
        "--sweep",
        type=_sweep,
        metavar="NAME=V1,V2,...",
        help="run every scenario x seed at each value of one scenario condition and plot each "
        "system's ATE/RTE/RRE against it: pedestrians (0-8, Dynamic), pedestrian_speed (m/s, "
        "0.1-2.5, Dynamic), zone_friction (0.01-1.5, SlipperyZone), ramp_angle (deg, 5-40, "
        "Ramp15/Ramp30), corridor_length (m, 5-30, SymmetricCorridor)",
    )
    p.add_argument(
        "--ray",
        nargs="?",
        const="local",
        metavar="ADDRESS",
        help="run the scenario x seed grid as Ray tasks: a local Ray without ADDRESS (or the "
        "cluster in $RAY_ADDRESS), 'auto' or 'ray://host:10001' for a cluster (extra 'ray')",
    )
    add_rerun(p)  # one scenario and one seed only, not on Ray
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from slamgym.evaluation import bench_runs
    from slamgym.evaluation.bench import BenchConfig, format_tables, run_bench, table_records

    out = Path(args.out)
    if args.rerun is not None and (error := _viewer_misuse(args)):
        print(f"slamgym bench: error: {error}", file=sys.stderr)
        return 1
    if not args.resume:
        if would_overwrite(out / "results.json", args.force):
            return 1
        saved = bench_runs.saved_runs(out)
        if saved and not args.force:
            print(
                f"{out / bench_runs.RUNS} holds {len(saved)} finished run(s) of an earlier "
                "bench; pass --resume to continue it, or --force to start over",
                file=sys.stderr,
            )
            return 1
    sweep, values = args.sweep or (None, ())
    if sweep is not None:
        from slamgym.evaluation.sweep import SweepError, check_sweep

        try:
            check_sweep(args.scenarios, sweep)
        except SweepError as exc:
            print(f"slamgym bench: error: {exc}", file=sys.stderr)
            return 2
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
        variation=args.variation,
        sweep=sweep,
        sweep_values=values,
    )
    grid = config.grid()
    try:
        viewer = open_viewer(args, f"bench {grid[0][0]} seed {grid[0][1]}")
    except RuntimeError as exc:  # ViewerError: no display, no rerun-sdk
        print(f"slamgym bench: error: {exc}", file=sys.stderr)
        return 1
    start = time.perf_counter()
    previous = signal.signal(signal.SIGTERM, _interrupt)  # `kill` stops as Ctrl-C does
    try:
        reused = len(bench_runs.finished_runs(out, config, grid)) if args.resume else 0
        results = run_bench(config, resume=args.resume, viewer=viewer)
    except bench_runs.ResumeError as exc:
        print(f"slamgym bench: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"\ninterrupted: {_resume_hint(config, grid)}", file=sys.stderr)
        return 130
    except Exception:  # a run failed: its traceback follows; the finished runs are kept
        print(f"\nslamgym bench failed: {_resume_hint(config, grid)}", file=sys.stderr)
        raise
    finally:
        signal.signal(signal.SIGTERM, previous)
        if viewer is not None:
            viewer.close()
    wall = time.perf_counter() - start
    print("\n" + format_tables(table_records(config, results)))
    if config.sweep:
        print(f"\nthe {config.sweep} sweep: {out}/results.md, plots {out}/sweep_*.png")
    elif len(config.seed_list) > 1:
        print(f"\nstatistics over the seeds: {out}/results.md, box plots in {out}/<scenario>/")
    sim = sum(res["sim_seconds"] for res in results)
    print(
        f"\n{sim:.0f} s simulated in {wall:.0f} s wall with {config.workers} worker(s)"
        + (f" ({reused} of the {len(grid)} runs reused)" if reused else "")
        + f"; results in {out}/"
    )
    return 0


def _viewer_misuse(args) -> str | None:
    """Why --rerun cannot be used with these options, else None."""
    seeds = args.seeds or [args.seed]
    if len(args.scenarios) != 1 or len(seeds) != 1:
        return (
            f"--rerun logs one run: pass one scenario and one seed (got --scenarios "
            f"{','.join(args.scenarios)} and seed(s) {','.join(map(str, seeds))})"
        )
    if args.sweep and len(args.sweep[1]) != 1:
        return f"--rerun logs one run: pass one --sweep value (got {len(args.sweep[1])})"
    if args.ray is not None:
        return "--rerun logs the run in this process; it cannot be combined with --ray"
    return None


def _resume_hint(config, grid) -> str:
    from slamgym.evaluation import bench_runs

    runs = Path(config.out) / bench_runs.RUNS
    done = sum(bench_runs.run_path(config.out, *run).exists() for run in grid)
    return (
        f"{done} of {len(grid)} runs finished, saved in {runs}/; resume with:\n"
        f"  {bench_runs.resume_command(config)}"
    )


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def _sweep(text: str):
    from slamgym.evaluation.sweep import parse_sweep

    try:
        return parse_sweep(text)
    except ValueError as exc:  # an unknown name, a bad or out-of-range value
        raise argparse.ArgumentTypeError(str(exc)) from None
