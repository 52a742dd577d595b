"""``slamgym record``: a scenario's episode to a ROS 2 bag (MCAP) with the seed's topics."""

from __future__ import annotations

import argparse
import sys

from slamgym.cli.args import (
    SCENARIO_NAMES,
    add_laps_and_seed,
    add_profile,
    add_variation,
    scenario_list,
)


def add_parser(sub) -> None:
    p = sub.add_parser(
        "record",
        help="record a scenario's episode to a ROS 2 bag (MCAP) with the seed's topics",
        description="Drive SCENARIO with the scripted teleop and write a rosbag2 bag (MCAP "
        "storage) to OUT with the seed's Table 3.1 topics, stamped with sim time: /scan "
        "(PointCloud2: x y z intensity ring time range, 10 Hz), /camera/compressed (JPEG, "
        "30 Hz, with --camera), /imu/data (200 Hz), /odom (wheel odometry), /ground_truth/odom, "
        "/joint_states (encoder angles), /tf, /tf_static, /clock; plus OUT/ground_truth.tum and "
        "OUT/slamgym.json (with the realism profile, the robot's drawn calibration and the "
        "episode's drawn start, driver and walks). "
        "Written to OUT.partial until complete; never overwrites OUT.",
    )
    p.add_argument("scenario", type=scenario_list, help=f"one of {SCENARIO_NAMES}")
    p.add_argument("out", help="bag folder to create (must not exist)")
    add_laps_and_seed(p)
    add_profile(p)
    add_variation(p)
    p.add_argument("--camera", action="store_true", help="also record the camera (slower)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from slamgym.agents.record import record
    from slamgym.rosbag import BagError

    if len(args.scenario) != 1:
        print(f"slamgym record: error: one scenario, got {args.scenario}", file=sys.stderr)
        return 2
    try:
        summary = record(
            args.scenario[0],
            args.out,
            laps=args.laps,
            seed=args.seed,
            camera=args.camera,
            progress=not args.quiet,
            profile=args.profile,
            variation=args.variation,
        )
    except BagError as exc:
        print(f"slamgym record: error: {exc}", file=sys.stderr)
        return 1
    print("\n".join(summary.lines()), flush=True)
    return 0
