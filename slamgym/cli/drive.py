"""``slamgym drive``: one scripted-teleop episode per scenario, and its report."""

from __future__ import annotations

import argparse

from slamgym.cli.args import (
    SCENARIO_NAMES,
    add_laps_and_seed,
    add_profile,
    add_variation,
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
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from slamgym.agents.drive import drive

    reports = []
    for name in args.scenario:
        report = drive(
            name,
            laps=args.laps,
            seed=args.seed,
            progress=not args.quiet,
            env_kwargs={"profile": args.profile, "variation": args.variation},
        )
        print("\n".join(report.lines()) + "\n", flush=True)
        reports.append(report.as_dict())
    write_json(args.json, reports[0] if len(reports) == 1 else reports)
    return 0
