"""``slamgym replay``: front-ends on a recorded bag, scored as ``slamgym bench`` scores them."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from slamgym.cli.args import add_frontends, add_rerun, open_viewer, would_overwrite

# replay's options -> the BagLayout fields they set
LAYOUT_FIELDS = {
    "lidar_topic": "lidar_topic",
    "imu_topic": "imu_topic",
    "odom_topic": "odom_topic",
    "gt_topic": "gt_topic",
    "gt": "gt_file",
    "extrinsics": "extrinsics_file",
    "base_frame": "base_frame",
    "lidar_model": "lidar_model",
    "lidar_rate": "lidar_rate_hz",
    "scan_stamp": "scan_stamp",
}


def add_parser(sub) -> None:
    p = sub.add_parser(
        "replay",
        help="run front-ends on a recorded bag (slamgym's, or a ROS 1 / ROS 2 bag from "
        "elsewhere) and print the bench tables",
        description="Stream BAG through the SlamEnv interface into the front-ends and score them "
        "as `slamgym bench` does (Δ = 10 m and 1 m). BAG is a bag folder written by `slamgym "
        "record` (read as it is), or any ROS 2 bag folder or ROS 1 .bag file: then name its "
        "topics below (a LiDAR or IMU topic is found by type when the bag has only one) and give "
        "the ground truth. Front-ends that need what the bag lacks (wheel encoders, an IMU) are "
        "skipped with a message. Details: docs/usage.md, 'Bags from elsewhere'.",
    )
    p.add_argument("bag", help="bag folder (rosbag2) or .bag file (ROS 1)")
    add_frontends(p)
    p.add_argument("--out", help="also write results.json/.csv/.md, TUM files and plots here")
    p.add_argument("--force", action="store_true", help="overwrite results already in --out")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    g = p.add_argument_group(
        "bags from elsewhere",
        "any of these reads BAG as a foreign bag, even one written by `slamgym record`",
    )
    g.add_argument(
        "--lidar-topic",
        help="sensor_msgs/PointCloud2 topic, e.g. /velodyne_points (default: the only one); "
        "fields x y z [intensity] [ring] [time]: ring and time are rebuilt when missing",
    )
    g.add_argument("--imu-topic", help="sensor_msgs/Imu topic, any rate (default: the only one)")
    g.add_argument(
        "--odom-topic",
        help="nav_msgs/Odometry wheel odometry, e.g. /odom: the wheel front-end (and those built "
        "on it) reads it in place of encoders; without it they are skipped",
    )
    gt = g.add_mutually_exclusive_group()
    gt.add_argument(
        "--gt-topic",
        help="ground-truth topic, world<-base_link: nav_msgs/Odometry, geometry_msgs/PoseStamped, "
        "PoseWithCovarianceStamped or TransformStamped (motion capture)",
    )
    gt.add_argument(
        "--gt", metavar="FILE.tum", help="ground truth as a TUM file (t x y z qx qy qz qw)"
    )
    g.add_argument(
        "--extrinsics",
        metavar="FILE.yaml",
        help="base_link<-lidar and base_link<-imu (keys lidar:, imu: with xyz: and quaternion: "
        "[x, y, z, w] or rpy: / rpy_deg:), used instead of /tf_static",
    )
    g.add_argument(
        "--base-frame", default="base_link", help="the robot's frame in /tf_static (base_link)"
    )
    g.add_argument(
        "--lidar-model",
        choices=("vlp16", "vlp16-hires"),
        default="vlp16",
        help="ring elevations for rebuilding ring: vlp16 (-15..15 deg every 2), vlp16-hires "
        "(-10..10 deg every 4/3)",
    )
    g.add_argument(
        "--lidar-rate", type=float, default=10.0, help="spin rate in Hz (10: 1800 columns a turn)"
    )
    g.add_argument(
        "--scan-stamp",
        choices=("start", "end"),
        default="start",
        help="what a cloud's stamp marks when its points have no time field (start)",
    )
    add_rerun(p)
    p.set_defaults(func=run)


def layout_from_args(args: argparse.Namespace):
    """The BagLayout the options give, or None when all are at BagLayout's defaults and BAG is
    not a ROS 1 .bag (BAG read as it is)."""
    from dataclasses import fields

    from slamgym.rosbag.layout import BagLayout

    defaults = {f.name: f.default for f in fields(BagLayout)}
    given = {field: getattr(args, option) for option, field in LAYOUT_FIELDS.items()}
    if given == {field: defaults[field] for field in given} and Path(args.bag).suffix != ".bag":
        return None
    return BagLayout(**given)


def run(args: argparse.Namespace) -> int:
    from slamgym.evaluation.bench import format_tables
    from slamgym.evaluation.replay import (
        NothingToRunError,
        replay,
        skip_message,
        write_replay_outputs,
    )
    from slamgym.rosbag import BagError

    if args.out and would_overwrite(Path(args.out) / "results.json", args.force):
        return 1
    try:
        layout = layout_from_args(args)
    except ValueError as exc:  # a bad option value
        print(f"slamgym replay: error: {exc}", file=sys.stderr)
        return 2
    try:
        viewer = open_viewer(args, f"replay {Path(args.bag).name}")
    except RuntimeError as exc:  # ViewerError: no display, no rerun-sdk
        print(f"slamgym replay: error: {exc}", file=sys.stderr)
        return 1
    try:
        result = replay(
            args.bag, tuple(args.frontends), progress=not args.quiet, layout=layout, viewer=viewer
        )
    except (BagError, NothingToRunError) as exc:
        print(f"slamgym replay: error: {exc}", file=sys.stderr)
        return 1
    finally:
        if viewer is not None:
            viewer.close()
    if result["skipped"]:
        print(skip_message(result["skipped"]), file=sys.stderr)
    print("\n" + format_tables(result["records"]))
    print(
        f"\n{result['sim_seconds']:.0f} s of {args.bag} replayed in {result['wall_seconds']:.0f} s"
    )
    if result.get("clouds_outside_ground_truth"):
        print(f"{result['clouds_outside_ground_truth']} clouds outside the ground truth skipped")
    if args.out:
        write_replay_outputs(args.out, result, tuple(args.frontends))
        print(f"results in {args.out}/")
    if viewer is not None:
        print(f"{viewer.scans} scans logged" + (f" to {args.rerun}" if args.rerun else ""))
    return 0
