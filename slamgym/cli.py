"""The ``slamgym`` command line: ``slamgym drive``, ``slamgym bench-sim`` (``--help`` on each)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def _scenario_list(text: str) -> list[str]:
    from slamgym.envs.scenarios import SCENARIOS, get_scenario

    if text.lower() == "all":
        return list(SCENARIOS)
    try:
        return [get_scenario(s.strip()).name for s in text.split(",") if s.strip()]
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from exc


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a number > 0")
    return value


def _write_json(path: str | None, payload) -> None:
    if path is None:
        return
    target = Path(path)
    tmp = target.with_suffix(target.suffix + ".tmp")
    tmp.write_text(json.dumps(payload, indent=2, default=float))
    tmp.replace(target)  # never a half-written file under the final name
    print(f"wrote {target}")


def cmd_drive(args: argparse.Namespace) -> int:
    from slamgym.drive import drive

    reports = []
    for name in args.scenario:
        report = drive(name, laps=args.laps, seed=args.seed, progress=not args.quiet)
        print("\n".join(report.lines()) + "\n", flush=True)
        reports.append(report.as_dict())
    _write_json(args.json, reports[0] if len(reports) == 1 else reports)
    return 0


def cmd_bench_sim(args: argparse.Namespace) -> int:
    from slamgym.bench_sim import bench_sim, format_table

    results = bench_sim(
        args.scenarios, seconds=args.seconds, repeats=args.repeats, camera_frames=args.camera_frames
    )
    print(format_table(results))
    _write_json(args.json, results)
    return 0


def build_parser() -> argparse.ArgumentParser:
    names = "Static, Dynamic, Ramp15, Ramp30, SymmetricCorridor, SlipperyZone"
    parser = argparse.ArgumentParser(
        prog="slamgym",
        description="Synthetic 3D-SLAM benchmark in MuJoCo + Gymnasium. Scenarios: "
        + names
        + " (case-insensitive).",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser(
        "drive",
        help="drive a scenario's route headless with the scripted teleop and report the run",
        description="Drive SCENARIO's route with the RouteFollower (the seed's joystick driver) "
        "and report distance, duration, wheel-encoder distance, max pitch and height, and slip.",
    )
    p.add_argument(
        "scenario", type=_scenario_list, help=f"one of {names}; a comma-separated list or 'all'"
    )
    p.add_argument("--laps", type=_positive_float, default=2.0, help="laps, fractions allowed (2)")
    p.add_argument("--seed", type=int, default=0, help="episode seed (0)")
    p.add_argument("--json", metavar="FILE", help="also write the report as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_drive)

    p = sub.add_parser(
        "bench-sim",
        help="measure the simulator's speed: real-time factor, LiDAR and camera cost",
        description="Real-time factor per scenario on one core (full LiDAR, IMU, encoders, no "
        "camera), the LiDAR's ms per scan beside a plain mj_multiRay cast of the same 28,800 "
        "rays in the same run, and the camera's ms per frame. Medians of --repeats runs.",
    )
    p.add_argument(
        "--scenarios", type=_scenario_list, default="all", help="comma-separated names or 'all'"
    )
    p.add_argument("--seconds", type=_positive_float, default=20.0, help="sim seconds per run (20)")
    p.add_argument("--repeats", type=int, default=3, help="runs per scenario; medians (3)")
    p.add_argument("--camera-frames", type=int, default=10, help="camera frames to time (10)")
    p.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    p.set_defaults(func=cmd_bench_sim)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if isinstance(getattr(args, "scenarios", None), str):
        args.scenarios = _scenario_list(args.scenarios)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
