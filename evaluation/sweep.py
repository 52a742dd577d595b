"""Robustness sweeps: the bench's grid over one scenario condition, its table and plots.

``slamgym bench --sweep NAME=V1,V2,...`` runs every scenario x value x seed (a condition of
:mod:`slamgym.envs.conditions`, passed to the env as its keyword) and, beside the per-run
tables, writes

* a **sweep record** per (scenario, front-end, Δ, value) in ``results.json`` (``"kind":
  "sweep"``): ATE, RTE and RRE over the seeds as :func:`~slamgym.evaluation.statistics.
  summarize` gives them (n, mean, std, min, max, ci95), and a **ground-truth record** per
  (scenario, value) (``"kind": "sweep_ground_truth"``): what the robot did, from its
  ground-truth trajectory: ``max_rise_m`` (the highest it got above its start: 0.55 m is the
  ramp's deck), ``distance_m`` driven and ``laps_completed``, over the seeds;
* the sweep tables in ``results.md``, the value as the first column;
* ``sweep_ate.png``, ``sweep_rte.png``, ``sweep_rre.png``: each system's error against the
  value, a panel per scenario (and per Δ for RTE and RRE), the seeds' standard deviation as
  error bars (none with one seed); ``sweep_ground_truth.png`` the rise and distance against
  the value.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

#: (record key, title, unit, decimals): what the sweep plots and tabulates
METRICS = (
    ("ate_m", "ATE", "m", 3),
    ("rte_pct", "RTE", "%", 2),
    ("rre_deg_per_m", "RRE", "°/m", 3),
)
GROUND_TRUTH = (
    ("max_rise_m", "max rise above the start", "m", 3),
    ("distance_m", "distance driven", "m", 1),
    ("laps_completed", "laps completed", "", 3),
)


class SweepError(ValueError):
    """A sweep the chosen scenarios cannot run (the message says why)."""


def parse_sweep(text: str) -> tuple[str, tuple]:
    """``"NAME=V1,V2,..."`` -> (NAME, values checked against the condition's type and range)."""
    from slamgym.envs.conditions import get_condition

    name, sep, values = text.partition("=")
    name = name.strip()
    if not sep or not name or not values.strip():
        raise SweepError(f"--sweep {text!r}: expected NAME=V1,V2,... (e.g. ramp_angle=10,20,30)")
    cond = get_condition(name)
    out = []
    for item in (v.strip() for v in values.split(",")):
        try:
            value = int(item) if cond.integer else float(item)
        except ValueError:
            kind = "an integer" if cond.integer else "a number"
            raise SweepError(f"--sweep {name}: {item!r} is not {kind}") from None
        out.append(cond.check(value))
    if len(set(out)) != len(out):
        raise SweepError(f"--sweep {text!r}: a value is given twice")
    return name, tuple(out)


def check_sweep(scenarios, name: str) -> None:
    """``SweepError`` unless condition ``name`` applies to every one of ``scenarios``."""
    from slamgym.envs.conditions import get_condition
    from slamgym.envs.scenarios import get_scenario

    cond = get_condition(name)
    wrong = [s for s in scenarios if get_scenario(s).name not in cond.scenarios]
    if wrong:
        raise SweepError(
            f"--sweep {name} ({cond.what}) does not apply to {', '.join(wrong)}; it applies to "
            f"{', '.join(cond.scenarios)}: pass --scenarios {','.join(cond.scenarios)}"
        )


def label(name: str, value) -> str:
    """``ramp_angle=20``: a value as folder names, run files and table columns show it."""
    return f"{name}={value:g}"


def max_rise(ground_truth) -> float:
    """The highest the trajectory got above its first pose (m)."""
    _, poses = ground_truth
    z = np.asarray(poses)[:, 2, 3]
    return float(z.max() - z[0])


def sweep_records(config, results: list[dict], records: list[dict]) -> list[dict]:
    """The sweep and ground-truth records (see the module docstring) of a sweep's runs."""
    from slamgym.evaluation.statistics import summarize

    name = config.sweep
    cells: dict[tuple, list[dict]] = {}
    for r in records:
        cells.setdefault((r["scenario"], r["frontend"], r["delta_m"], r["sweep_value"]), []).append(
            r
        )
    out = []
    for (scenario, frontend, delta, value), rows in cells.items():
        rec = {
            "kind": "sweep", "scenario": scenario, "frontend": frontend, "delta_m": delta,
            "sweep": name, "sweep_value": value, "seeds": sorted(r["seed"] for r in rows),
        }  # fmt: skip
        for key, *_ in METRICS:
            rec[key] = summarize(r.get(key) for r in rows)
        out.append(rec)
    runs: dict[tuple, list[dict]] = {}
    for res in results:
        runs.setdefault((res["scenario"], res["conditions"][name]), []).append(res)
    for (scenario, value), group in runs.items():
        rec = {
            "kind": "sweep_ground_truth", "scenario": scenario, "sweep": name,
            "sweep_value": value, "seeds": sorted(res["seed"] for res in group),
            "max_rise_m": summarize(max_rise(res["ground_truth"]) for res in group),
            "distance_m": summarize(_distance(res["ground_truth"]) for res in group),
            "laps_completed": summarize(res["laps_completed"] for res in group),
        }  # fmt: skip
        out.append(rec)
    return out


def _distance(ground_truth) -> float:
    _, poses = ground_truth
    p = np.asarray(poses)[:, :3, 3]
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


def _cell(s: dict, decimals: int) -> str:
    if not s or s["n"] == 0:
        return "–"
    if s["std"] is None:
        return f"{s['mean']:.{decimals}f}"
    return f"{s['mean']:.{decimals}f} ± {s['std']:.{decimals}f}"


def markdown(config, sweep: list[dict]) -> str:
    """The sweep section of ``results.md``: per scenario, the errors and the ground truth."""
    from slamgym.envs.conditions import get_condition
    from slamgym.evaluation.bench import _render
    from slamgym.evaluation.statistics import ate_delta_m

    name = config.sweep
    cond = get_condition(name)
    head = f"{name} ({cond.unit})" if cond.unit else name
    seeds = ("seeds " if len(config.seed_list) > 1 else "seed ") + ", ".join(
        map(str, config.seed_list)
    )
    parts = [
        f"## Sweep of {name} ({cond.what}) over {seeds}",
        "Each cell: the mean over the seeds ± their standard deviation (the sample's; the mean "
        "alone with one seed). The per-seed min–max and 95 % confidence intervals are in "
        'results.json (`"kind": "sweep"`).',
    ]
    errors = [r for r in sweep if r["kind"] == "sweep"]
    truth = [r for r in sweep if r["kind"] == "sweep_ground_truth"]
    deltas = sorted({r["delta_m"] for r in errors}, reverse=True)
    ate_delta = ate_delta_m(errors)  # ATE does not depend on Δ: shown once
    for scenario in dict.fromkeys(r["scenario"] for r in errors):
        mine = [r for r in errors if r["scenario"] == scenario]
        index = {(r["sweep_value"], r["frontend"], r["delta_m"]): r for r in mine}
        cols = [("ate_m", ate_delta, "ATE m")] + [
            (key, d, f"{title} {unit} Δ {d:g} m")
            for d in deltas
            for key, title, unit, _ in METRICS[1:]
        ]
        rows = [[head, "front-end", *(c[2] for c in cols)]]
        for value in sorted({r["sweep_value"] for r in mine}):
            for fe in dict.fromkeys(r["frontend"] for r in mine):
                cells = []
                for key, d, _ in cols:
                    rec = index.get((value, fe, d))
                    dec = next(m[3] for m in METRICS if m[0] == key)
                    cells.append(_cell(rec[key], dec) if rec else "–")
                rows.append([f"{value:g}", fe, *cells])
        parts.append(f"### {scenario}: errors against {name}\n\n{_render(rows, markdown=True)}")
        gt = sorted((r for r in truth if r["scenario"] == scenario), key=lambda r: r["sweep_value"])
        rows = [[head, *(f"{t} ({u})" if u else t for _, t, u, _ in GROUND_TRUTH)]]
        rows += [
            [f"{r['sweep_value']:g}", *(_cell(r[k], d) for k, _, _, d in GROUND_TRUTH)] for r in gt
        ]
        parts.append(
            f"### {scenario}: what the robot did (ground truth) against {name}\n\n"
            + _render(rows, markdown=True)
        )
    return "\n\n".join(parts)


def plot(config, sweep: list[dict], out: Path) -> list[Path]:
    """``sweep_ate.png``, ``sweep_rte.png``, ``sweep_rre.png`` and ``sweep_ground_truth.png``
    in ``out``; returns their paths."""
    from slamgym.envs.conditions import get_condition
    from slamgym.evaluation.bench import _atomic_plot
    from slamgym.evaluation.statistics import ate_delta_m

    cond = get_condition(config.sweep)
    xlabel = f"{config.sweep} ({cond.unit})" if cond.unit else config.sweep
    errors = [r for r in sweep if r["kind"] == "sweep"]
    truth = [r for r in sweep if r["kind"] == "sweep_ground_truth"]
    deltas = sorted({r["delta_m"] for r in errors}, reverse=True)
    paths = []
    for key, title, unit, _ in METRICS:
        rows = [ate_delta_m(errors)] if key == "ate_m" else deltas
        path = Path(out) / f"sweep_{title.lower()}.png"
        draw = functools.partial(
            _error_figure, key=key, title=title, unit=unit, deltas=rows, xlabel=xlabel
        )
        _atomic_plot(draw, errors, path)
        paths.append(path)
    path = Path(out) / "sweep_ground_truth.png"
    _atomic_plot(functools.partial(_truth_figure, xlabel=xlabel), truth, path)
    return [*paths, path]


def _series(records: list[dict], key: str):
    """(values, means, standard deviations) of ``records``' ``key``, sorted by value."""
    records = sorted(records, key=lambda r: r["sweep_value"])
    x = np.array([r["sweep_value"] for r in records], dtype=float)
    mean = np.array([np.nan if r[key]["mean"] is None else r[key]["mean"] for r in records])
    std = np.array([0.0 if r[key]["std"] is None else r[key]["std"] for r in records])
    return x, mean, std


def _error_figure(errors, path, *, key, title, unit, deltas, xlabel) -> None:
    from slamgym.evaluation.plots import plt  # the Agg backend, set there

    scenarios = list(dict.fromkeys(r["scenario"] for r in errors))
    fig, axes = plt.subplots(
        len(deltas),
        len(scenarios),
        figsize=(5.5 * len(scenarios), 3.8 * len(deltas)),
        squeeze=False,
    )
    for row, delta in enumerate(deltas):
        for col, scenario in enumerate(scenarios):
            ax = axes[row, col]
            mine = [r for r in errors if r["scenario"] == scenario and r["delta_m"] == delta]
            shown = False
            for fe in dict.fromkeys(r["frontend"] for r in mine):
                x, mean, std = _series([r for r in mine if r["frontend"] == fe], key)
                ax.errorbar(x, mean, yerr=std, marker="o", ms=4, capsize=3, lw=1.2, label=fe)
                shown |= bool(np.isfinite(mean).any())
            if not shown:  # e.g. RTE at Δ = 10 m on a run shorter than 10 m
                ax.text(0.5, 0.5, "no values", ha="center", transform=ax.transAxes, color="0.4")
            ax.set_xticks(sorted({r["sweep_value"] for r in mine}))
            where = "" if key == "ate_m" else f", Δ = {delta:g} m"
            ax.set_title(f"{scenario}: {title}{where}", fontsize=10)
            ax.set_xlabel(xlabel)
            ax.set_ylabel(f"{title} ({unit})")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    seeds = sorted({s for r in errors for s in r["seeds"]})
    bars = "error bars: ±1 std over the seeds" if len(seeds) > 1 else "one seed: no error bars"
    which = f"seed{'s' if len(seeds) > 1 else ''} {', '.join(map(str, seeds))}"
    fig.suptitle(f"{title} against {xlabel}; {which} ({bars})", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _truth_figure(truth, path, *, xlabel) -> None:
    from slamgym.evaluation.plots import plt  # the Agg backend, set there

    panels = GROUND_TRUTH[:2]
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 3.8), squeeze=False)
    for ax, (key, title, unit, _) in zip(axes.flat, panels):
        for scenario in dict.fromkeys(r["scenario"] for r in truth):
            x, mean, std = _series([r for r in truth if r["scenario"] == scenario], key)
            ax.errorbar(x, mean, yerr=std, marker="o", ms=4, capsize=3, lw=1.2, label=scenario)
            ax.set_xticks(x)
        ax.set_title(f"ground truth: {title}", fontsize=10)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(f"{title} ({unit})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
