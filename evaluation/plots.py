"""PNG plots for the bench: top-view trajectories, translation error against distance, and the
seeds' spread as box plots.

Estimates are drawn as they are, anchored at the true start pose (world<-odom = the ground
truth's first pose), not aligned: the drift a front-end accumulates is what the plot shows.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _anchored(gt_poses: np.ndarray, est_poses: np.ndarray) -> np.ndarray:
    """Estimate positions in the world frame, from the true start pose."""
    return np.einsum("ij,nj->ni", gt_poses[0], np.c_[est_poses[:, :3, 3], np.ones(len(est_poses))])[
        :, :3
    ]


def _distance(positions: np.ndarray) -> np.ndarray:
    return np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(positions, axis=0), axis=1))))


def plot_trajectories(result: dict, path: Path) -> None:
    _, gt = result["ground_truth"]
    fig, ax = plt.subplots(figsize=(8, 6))
    ax.plot(gt[:, 0, 3], gt[:, 1, 3], "k-", lw=2.0, label="ground truth")
    for name, (_, est) in result["estimates"].items():
        p = _anchored(gt, est)
        ax.plot(p[:, 0], p[:, 1], lw=1.0, label=name)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{result['scenario']}: top view (estimates anchored at the true start)")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_error_vs_distance(results: list[dict], path: Path) -> None:
    n = len(results)
    cols = min(3, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(5 * cols, 3.5 * rows), squeeze=False)
    for ax, res in zip(axes.flat, results):
        _, gt = res["ground_truth"]
        dist = _distance(gt[:, :3, 3])
        for name, (_, est) in res["estimates"].items():
            err = np.linalg.norm(_anchored(gt, est) - gt[:, :3, 3], axis=1)
            ax.plot(dist, err, lw=1.0, label=name)
        ax.set_title(res["scenario"])
        ax.set_xlabel("distance travelled (m)")
        ax.set_ylabel("position error (m)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes.flat[n:]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_seed_boxes(records: list[dict], path: Path) -> None:
    """One scenario's per-seed records as box plots: a panel per metric (ATE once, as in
    results.md; RTE and RRE at every Δ), a box per front-end, each seed a dot on it (those a
    metric could not be computed for are left out)."""
    from slamgym.evaluation.statistics import METRICS, ate_delta_m

    deltas = sorted({r["delta_m"] for r in records}, reverse=True)
    panels = [(ate_delta_m(records), METRICS[0])] + [(d, m) for d in deltas for m in METRICS[1:]]
    frontends = list(dict.fromkeys(r["frontend"] for r in records))
    fig, axes = plt.subplots(1, len(panels), figsize=(3.2 * len(panels), 3.8), squeeze=False)
    for ax, (delta, (key, name, unit, _)) in zip(axes.flat, panels):
        values = [
            [
                float(r[key])
                for r in records
                if r["frontend"] == fe and r["delta_m"] == delta and r.get(key) is not None
                and math.isfinite(r[key])
            ]
            for fe in frontends
        ]  # fmt: skip
        ax.boxplot([v if v else [math.nan] for v in values], showfliers=False)
        for i, v in enumerate(values, start=1):
            ax.plot(np.full(len(v), i) + np.linspace(-0.12, 0.12, len(v)), v, "k.", ms=5)
        ax.set_xticks(range(1, len(frontends) + 1), frontends, rotation=30, ha="right", fontsize=8)
        if not any(values):
            ax.text(0.5, 0.5, "no values", ha="center", transform=ax.transAxes, color="0.4")
        where = "" if key == "ate_m" else f", Δ = {delta:g} m"
        ax.set_title(f"{name} ({unit}){where}", fontsize=9)
        ax.grid(alpha=0.3, axis="y")
    seeds = sorted({r["seed"] for r in records})
    fig.suptitle(f"{records[0]['scenario']}: {len(seeds)} seeds ({', '.join(map(str, seeds))})")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
