"""How much a ground truth's own errors add to ATE, RTE and RRE: a sensitivity table.

The real figures slamgym is compared with (IILABS 3D, docs/realism.md) score the LiDAR
odometry against a motion-capture body whose frame was tied to the LiDAR's by a CAD
translation with the identity rotation, on clocks synchronised over NTP. Neither the residual
rotation nor the clock offset is published, so slamgym does not model them. This script
measures what they would do, without choosing a value: it takes a bench run's trajectories
(``DIR/<scenario>/ground_truth.tum`` and ``DIR/<scenario>/<front-end>.tum``) and re-scores the
estimate

* with its body frame rotated by a fixed ``--angles`` degrees about base_link's x, y and z in
  turn (a reference frame mounted at that angle to the sensor: ``P @ X``), and
* against the ground truth read ``--offsets`` seconds late (a clock offset).

One JSON line per case (ATE m, RTE %, RRE deg/m at Delta = ``--delta`` m), the unperturbed
case first:

    .venv/bin/python benchmarks/reference_sensitivity.py --run bench_results \\
        --scenario Static --frontend kiss-icp-iilabs
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from slamgym.evaluation.metrics import evaluate
from slamgym.trajectory import Trajectory, read_tum


def rotated_body(traj: Trajectory, axis: str, degrees: float) -> Trajectory:
    """``traj`` with every pose right-multiplied by a rotation of ``degrees`` about ``axis``."""
    X = np.eye(4)
    X[:3, :3] = Rotation.from_euler(axis, degrees, degrees=True).as_matrix()
    return Trajectory(traj.stamps, traj.poses @ X)


def read_late(gt: Trajectory, offset: float) -> Trajectory:
    """The ground truth at ``stamps + offset`` (interpolated; clamped at the ends), on the old
    stamps: a reference clock running ``offset`` s behind."""
    t = np.clip(gt.stamps + offset, gt.stamps[0], gt.stamps[-1])
    xyz = np.column_stack([np.interp(t, gt.stamps, gt.positions[:, k]) for k in range(3)])
    rot = Slerp(gt.stamps, Rotation.from_matrix(gt.rotations))(t)
    return Trajectory.from_xyz_quat(gt.stamps, xyz, rot.as_quat())


def score(gt: Trajectory, est: Trajectory, delta: float) -> dict:
    r = evaluate(gt, est, delta)
    return {
        "ate_m": round(r.ate_m, 4),
        "rte_pct": round(r.rte_pct, 3),
        "rre_deg_m": round(r.rre_deg_per_m, 4),
    }


def main(argv=None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--run", required=True, help="a bench output directory")
    ap.add_argument("--scenario", default="Static")
    ap.add_argument("--frontend", default="kiss-icp-iilabs")
    ap.add_argument("--angles", default="0.25,0.5,1,2", help="degrees, comma-separated")
    ap.add_argument("--offsets", default="0.005,0.01,0.02,0.05", help="seconds, comma-separated")
    ap.add_argument("--delta", type=float, default=10.0, help="RPE's Delta (m)")
    args = ap.parse_args(argv)
    folder = Path(args.run) / args.scenario
    gt_path, est_path = folder / "ground_truth.tum", folder / f"{args.frontend}.tum"
    for path in (gt_path, est_path):
        if not path.is_file():
            raise SystemExit(f"{path} not found; expected a bench run's <scenario>/ folder")
    gt, est = read_tum(gt_path), read_tum(est_path)
    rows = [{"case": "as run", **score(gt, est, args.delta)}]
    print(json.dumps(rows[-1]), flush=True)
    for angle in (float(a) for a in args.angles.split(",")):
        for axis in "xyz":
            case = {"case": f"frame {axis} {angle:g} deg"}
            rows.append({**case, **score(gt, rotated_body(est, axis, angle), args.delta)})
            print(json.dumps(rows[-1]), flush=True)
    for offset in (float(o) for o in args.offsets.split(",")):
        case = {"case": f"clock {1000 * offset:g} ms"}
        rows.append({**case, **score(read_late(gt, offset), est, args.delta)})
        print(json.dumps(rows[-1]), flush=True)
    return rows


if __name__ == "__main__":
    main()
