"""``slamgym drive``: one scripted-teleop episode per scenario, and its report."""

from __future__ import annotations

import argparse
import contextlib
import sys

from slamgym.cli.args import (
    SCENARIO_NAMES,
    add_laps_and_seed,
    add_profile,
    add_rerun,
    add_variation,
    open_viewer,
    scenario_list,
    write_json,
)


def add_parser(sub) -> None:
    p = sub.add_parser(
        "drive",
        help="drive a scenario's route headless with the scripted teleop and report the run",
        description="Drive SCENARIO's route with the RouteFollower (the seed's joystick driver) "
        "and report distance, duration, wheel-encoder distance, max pitch and height, and slip.",
    )
    p.add_argument(
        "scenario",
        type=scenario_list,
        help=f"one of {SCENARIO_NAMES}; a comma-separated list or 'all'",
    )
    add_laps_and_seed(p)
    add_profile(p)
    add_variation(p)
    p.add_argument("--json", metavar="FILE", help="also write the report as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_rerun(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from slamgym.agents.drive import drive

    if args.rerun is not None and len(args.scenario) != 1:
        print(
            f"slamgym drive: error: --rerun records one scenario, got {len(args.scenario)} "
            f"({', '.join(args.scenario)})",
            file=sys.stderr,
        )
        return 1
    try:
        viewer = open_viewer(args, f"drive {args.scenario[0]} seed {args.seed}")
    except RuntimeError as exc:  # ViewerError: no display, no rerun-sdk
        print(f"slamgym drive: error: {exc}", file=sys.stderr)
        return 1
    hooks = {} if viewer is None else {"on_reset": viewer.log, "on_step": viewer.log}
    reports = []
    with viewer if viewer is not None else contextlib.nullcontext():
        for name in args.scenario:
            report = drive(
                name,
                laps=args.laps,
                seed=args.seed,
                progress=not args.quiet,
                env_kwargs={"profile": args.profile, "variation": args.variation},
                wrap=None if viewer is None else viewer.attach,
                **hooks,
            )
            print("\n".join(report.lines()) + "\n", flush=True)
            reports.append(report.as_dict())
    if viewer is not None:
        print(f"{viewer.scans} scans logged" + (f" to {args.rerun}" if args.rerun else ""))
    write_json(args.json, reports[0] if len(reports) == 1 else reports)
    return 0
