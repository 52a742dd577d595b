"""Check every scenario's route against the seed's Table 3.2 and against the scene's obstacles.

Per scenario it prints: the lap's polyline length, the two-lap distance against Table 3.2 (% off),
the two-lap duration expected at an average speed (default 0.75 m/s, the table's own average)
against the table, the smallest clearance between the route and any static box (sampled every
``--step`` metres, in the XY plane; floor patches and the geoms the route drives over, the
ramps, are ignored), and the scene's geom count, which proves the MJCF compiles.

    python benchmarks/route_report.py
    python benchmarks/route_report.py --scenarios Static,Ramp30 --speed 0.8
"""

from __future__ import annotations

import argparse
import sys

import mujoco

from slamgym.envs import route_geometry as rg
from slamgym.envs.scenarios import SCENARIOS, get_scenario
from slamgym.paths import asset_path

LENGTH_TOLERANCE = 0.05  # a lap must be within 5 % of half the table's two-lap distance
MIN_CLEARANCE_M = 1.0  # what a route is designed to keep from obstacles


def report(name: str, speed: float, step: float) -> dict:
    spec = get_scenario(name)
    model = mujoco.MjModel.from_xml_path(str(asset_path(spec.scene)))
    polyline = rg.polyline_length(spec.route)
    lap = rg.spec_lap_length(spec)
    two_laps = 2.0 * lap
    c = rg.route_clearance(spec, model, step=step)
    return {
        "name": spec.name,
        "scene": spec.scene,
        "ngeom": model.ngeom,
        "waypoints": len(spec.route),
        "polyline_m": polyline,
        "lap_m": lap,
        "two_laps_m": two_laps,
        "table_m": spec.table_distance_m,
        "dist_pct": 100.0 * (two_laps / spec.table_distance_m - 1.0),
        "duration_s": two_laps / speed,
        "table_s": spec.table_duration_s,
        "dur_pct": 100.0 * (two_laps / speed / spec.table_duration_s - 1.0),
        "clearance": c,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--scenarios",
        default=",".join(SCENARIOS),
        help="comma-separated scenario names (case-insensitive); default: all six",
    )
    parser.add_argument(
        "--speed", type=float, default=0.75, help="average speed for the duration, m/s"
    )
    parser.add_argument(
        "--step", type=float, default=0.1, help="route sampling step for the clearance, m"
    )
    args = parser.parse_args(argv)
    if not args.speed > 0:
        parser.error(f"--speed {args.speed}: expected a positive speed in m/s")

    rows = [report(n.strip(), args.speed, args.step) for n in args.scenarios.split(",") if n]
    header = (
        f"{'scenario':<18} {'ngeom':>5} {'wp':>3} {'lap m':>7} {'2 laps':>7} {'table':>6} "
        f"{'dist %':>7} {'2-lap s':>8} {'table s':>8} {'dur %':>6} {'clear m':>7}  nearest obstacle"
    )
    print(header)
    print("-" * len(header))
    failed = False
    for r in rows:
        c = r["clearance"]
        ok_len = abs(r["lap_m"] / (r["table_m"] / 2) - 1.0) <= LENGTH_TOLERANCE
        ok_clear = c.distance >= MIN_CLEARANCE_M
        failed |= not (ok_len and ok_clear)
        flag = (
            ""
            if ok_len and ok_clear
            else "  <-- "
            + ("length " if not ok_len else "")
            + ("clearance" if not ok_clear else "")
        )
        print(
            f"{r['name']:<18} {r['ngeom']:>5} {r['waypoints']:>3} {r['lap_m']:>7.1f} "
            f"{r['two_laps_m']:>7.1f} {r['table_m']:>6.0f} {r['dist_pct']:>+7.1f} "
            f"{r['duration_s']:>8.1f} {r['table_s']:>8.2f} {r['dur_pct']:>+6.1f} "
            f"{c.distance:>7.2f}  {c.obstacle} at ({c.point[0]:.1f}, {c.point[1]:.1f}){flag}"
        )
        if abs(r["polyline_m"] - r["lap_m"]) > 1e-9:
            print(
                f"{'':<18} polyline through the attempt waypoint {r['polyline_m']:.1f} m; "
                f"lap counts the attempt as an out-and-back spur instead"
            )
    print(
        f"\nlap m: one lap as driven (attempt spurs counted out and back); 2-lap s at "
        f"{args.speed} m/s; clearance from the route's centre line to the nearest static box "
        f"(robot: 0.7 m wide, 1.1 m long)."
    )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
