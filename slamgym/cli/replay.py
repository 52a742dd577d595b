"""``slamgym replay``: front-ends on a recorded bag, scored as ``slamgym bench`` scores them."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from slamgym.cli.args import add_frontends, add_rerun, open_viewer, would_overwrite


def add_parser(sub) -> None:
    p = sub.add_parser(
        "replay",
        help="run front-ends on a recorded bag and print the bench tables",
        description="Stream BAG (slamgym's topic layout) through the SlamEnv interface into "
        "the front-ends and score them as `slamgym bench` does (Δ = 10 m and 1 m).",
    )
    p.add_argument("bag", help="bag folder written by `slamgym record`")
    add_frontends(p)
    p.add_argument("--out", help="also write results.json/.csv/.md, TUM files and plots here")
    p.add_argument("--force", action="store_true", help="overwrite results already in --out")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_rerun(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from slamgym.evaluation.bench import format_tables
    from slamgym.evaluation.replay import replay, write_replay_outputs
    from slamgym.rosbag import BagError

    if args.out and would_overwrite(Path(args.out) / "results.json", args.force):
        return 1
    try:
        viewer = open_viewer(args, f"replay {Path(args.bag).name}")
    except RuntimeError as exc:  # ViewerError: no display, no rerun-sdk
        print(f"slamgym replay: error: {exc}", file=sys.stderr)
        return 1
    try:
        result = replay(args.bag, tuple(args.frontends), progress=not args.quiet, viewer=viewer)
    except BagError as exc:
        print(f"slamgym replay: error: {exc}", file=sys.stderr)
        return 1
    finally:
        if viewer is not None:
            viewer.close()
    print("\n" + format_tables(result["records"]))
    print(
        f"\n{result['sim_seconds']:.0f} s of {args.bag} replayed in {result['wall_seconds']:.0f} s"
    )
    if args.out:
        write_replay_outputs(args.out, result, tuple(args.frontends))
        print(f"results in {args.out}/")
    if viewer is not None:
        print(f"{viewer.scans} scans logged" + (f" to {args.rerun}" if args.rerun else ""))
    return 0
