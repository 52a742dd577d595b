"""slamgym-pgo's graph alone, over an odometry a bench run already wrote, on the same drive.

A graph setting can be compared without running its odometry again: the odometry's poses
come from its TUM file in a bench output (full precision; e.g. ``vineslam.tum``, whose filter
is deterministic, so this gives the bench's ``vineslam-pgo`` row to the last digit), the
observations from a drive recorded by ``benchmarks/odometry_replay.py`` (the same scenario,
laps and seed as the bench). For each positional entry (JSON, :class:`PgoConfig` fields) it
prints one JSON line: ATE m, RTE % and RRE deg/m at Delta = ``--delta`` (10 m), and the graph's
counters.

    .venv/bin/python benchmarks/graph_replay.py --cache /tmp/slippery.pkl \\
        --odometry bench_results/SlipperyZone/vineslam.tum '{"ground": false}' '{"ground": true}'
"""

from __future__ import annotations

import argparse
import json
import pickle
from pathlib import Path

import numpy as np
from odometry_replay import attach_points  # this directory's script

import slamgym  # noqa: F401  (registers the envs)
from slamgym.evaluation.frontends import FrontendSpec
from slamgym.evaluation.frontends.base import Frontend
from slamgym.evaluation.frontends.slamgym_pgo import SlamgymPgo
from slamgym.evaluation.metrics import evaluate
from slamgym.trajectory import Trajectory, read_tum


class RecordedOdometry(Frontend):
    """Gives back ``poses`` (N, 4, 4) one per update, in order."""

    name = "recorded"

    def __init__(self, poses: np.ndarray, source: str = "") -> None:
        self.poses, self.source = np.asarray(poses, dtype=float), source
        self.i = 0

    def reset(self, spec: FrontendSpec) -> None:
        self.i = 0

    def update(self, obs, time: float) -> np.ndarray:
        if self.i >= len(self.poses):
            raise IndexError(f"{self.source}: {len(self.poses)} poses, asked for pose {self.i}")
        self.i += 1
        return self.poses[self.i - 1].copy()

    def requires(self) -> frozenset[str]:
        return frozenset({"lidar"})

    def config(self) -> dict:
        return {"name": self.name, "source": self.source}


def run_graph(spec, seq, poses: np.ndarray, source: str, options: dict):
    """(the graph after the drive, its output per scan) over the recorded ``poses``."""
    fe = SlamgymPgo(RecordedOdometry(poses, source), **options)
    fe.reset(spec)
    return fe, [np.array(fe.update(obs, t)) for obs, t, _ in seq]


def replay(spec, seq, poses: np.ndarray, source: str, options: dict, delta: float = 10.0) -> dict:
    fe, est = run_graph(spec, seq, poses, source, options)
    stamps = [t for _, t, _ in seq]
    r = evaluate(Trajectory(stamps, [G for _, _, G in seq]), Trajectory(stamps, est), delta)
    return {"options": options, "ate_m": round(r.ate_m, 4), "rte_pct": round(r.rte_pct, 3),
            "rre_deg_m": round(r.rre_deg_per_m, 4), "delta_m": delta,
            "stats": dict(fe.stats)}  # fmt: skip


def main(argv=None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cache", required=True, help="a drive recorded by odometry_replay.py")
    ap.add_argument("--odometry", required=True, help="the odometry's TUM file, same drive")
    ap.add_argument("--delta", type=float, default=10.0, help="RPE's Delta (m)")
    ap.add_argument("options", nargs="*", default=["{}"], help="JSON PgoConfig fields, each")
    args = ap.parse_args(argv)
    spec, seq = pickle.loads(Path(args.cache).read_bytes())
    poses = read_tum(args.odometry).poses
    if len(poses) != len(seq):
        raise SystemExit(f"{args.odometry}: {len(poses)} poses for a drive of {len(seq)} scans")
    spec = attach_points(spec)
    rows = []
    for text in args.options:
        rows.append(replay(spec, seq, poses, args.odometry, json.loads(text), args.delta))
        print(json.dumps(rows[-1]), flush=True)
    return rows


if __name__ == "__main__":
    main()
