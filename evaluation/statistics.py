"""Statistics over the seeds of a bench: each cell's spread, and the front-ends compared seed by
seed.

When the records hold more than one seed, :func:`seed_statistics` gives

* an **aggregate** record per (profile, scenario, front-end, Δ) cell: for ATE, RTE and RRE the
  number of seeds with a value ``n`` (a metric that could not be computed, e.g. a path shorter
  than Δ, is left out), ``mean``, ``std`` (the sample's, n − 1), ``min``, ``max`` and the 95 %
  confidence interval of the mean, Student t: ``mean ± t(0.975, n − 1) · std / √n``
  (``std`` and the interval are null below 2 seeds);
* a **comparison** record per (profile, scenario, Δ, metric, pair of front-ends A, B) over the
  seeds where both have a value: how many seeds each had the lower error (``a_better``,
  ``b_better``, ``ties``), the median of A − B, and the two-sided Wilcoxon signed-rank p-value
  (``scipy.stats.wilcoxon``: zero differences dropped, exact for up to 50 seeds, exhaustive
  permutations when differences tie). The p-value is null, with a ``note``, below
  ``MIN_PAIRED_SEEDS`` paired seeds or when every difference is zero. With n non-zero
  differences no p can fall below 2^(1 − n) (``p_floor``): 0.25 for 3 seeds, 0.0625 for 5; 6 are
  the fewest that can reach 0.05.

The records go into ``results.json`` after the per-seed ones (told apart by ``"kind"``), the
tables into ``results.md``, and a box plot per scenario to ``<scenario>/box_plot.png``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path

import numpy as np

#: (record key, name, unit, decimals in the tables)
METRICS = (
    ("ate_m", "ATE", "m", 3),
    ("rte_pct", "RTE", "%", 2),
    ("rre_deg_per_m", "RRE", "°/m", 3),
)
CONFIDENCE = 0.95
#: the fewest seeds a paired test is run on (the exact test on one pair can only give p = 1)
MIN_PAIRED_SEEDS = 2


def _value(record: dict, key: str) -> float | None:
    v = record.get(key)
    return float(v) if isinstance(v, int | float) and math.isfinite(v) else None


def summarize(values) -> dict:
    """``n``, ``mean``, ``std`` (n − 1), ``min``, ``max``, ``ci95`` = [low, high] of the finite
    ``values``; null where there are too few."""
    x = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    n = len(x)
    out = {"n": n, "mean": None, "std": None, "min": None, "max": None, "ci95": None}
    if n == 0:
        return out
    out.update(mean=float(x.mean()), min=float(x.min()), max=float(x.max()))
    if n >= 2:
        from scipy import stats

        std = float(x.std(ddof=1)) if x.max() > x.min() else 0.0  # no rounding residue
        half = float(stats.t.ppf(0.5 + CONFIDENCE / 2, n - 1)) * std / math.sqrt(n)
        out.update(std=std, ci95=[out["mean"] - half, out["mean"] + half])
    return out


def paired(a: list[float], b: list[float]) -> dict:
    """A against B on the same seeds (``a[i]``, ``b[i]``: seed i's errors; lower is better)."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    nonzero = int(np.count_nonzero(d))
    out = {
        "n": len(d),
        "a_better": int((d < 0).sum()),
        "b_better": int((d > 0).sum()),
        "ties": len(d) - nonzero,
        "median_difference": float(np.median(d)) if len(d) else None,
        "wilcoxon_p": None,
        "p_floor": 2.0 ** (1 - nonzero) if nonzero else None,
        "note": None,
    }
    if len(d) < MIN_PAIRED_SEEDS:
        out["note"] = f"fewer than {MIN_PAIRED_SEEDS} paired seeds: no test"
    elif nonzero == 0:
        out["note"] = "every difference is zero: no test"
    else:
        from scipy import stats

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            p = stats.wilcoxon(a, b, zero_method="wilcox", alternative="two-sided").pvalue
        out["wilcoxon_p"] = float(p)
    return out


@dataclass
class SeedStatistics:
    """The per-seed records (``runs``) and what :func:`seed_statistics` made of them."""

    runs: list[dict]
    aggregates: list[dict]
    comparisons: list[dict]

    def records(self) -> list[dict]:
        return self.aggregates + self.comparisons

    def markdown(self) -> str:
        """The statistics section of ``results.md``, to follow its tables (empty with one
        seed)."""
        return "\n\n" + _markdown(self.aggregates, self.comparisons) if self.aggregates else ""

    def plot(self, out: Path) -> None:
        """``out/<scenario>/box_plot.png`` per scenario (none with one seed)."""
        if not self.aggregates:
            return
        from slamgym.evaluation.plots import plot_seed_boxes

        for scenario in dict.fromkeys(r["scenario"] for r in self.runs):
            folder = Path(out) / scenario
            folder.mkdir(parents=True, exist_ok=True)
            plot_seed_boxes(
                [r for r in self.runs if r["scenario"] == scenario], folder / "box_plot.png"
            )


def seed_statistics(records: list[dict]) -> SeedStatistics:
    """Aggregates and comparisons of the per-seed ``records`` (see the module docstring); both
    empty unless the records hold more than one seed."""
    runs = [r for r in records if "kind" not in r]
    if len({r.get("seed") for r in runs}) < 2:
        return SeedStatistics(runs, [], [])
    cells: dict[tuple, list[dict]] = {}
    for r in runs:
        key = (r.get("profile"), r["scenario"], r["frontend"], r["delta_m"])
        cells.setdefault(key, []).append(r)
    aggregates = []
    for (profile, scenario, frontend, delta), rows in cells.items():
        rows = sorted(rows, key=lambda r: r["seed"])
        record = {
            "kind": "aggregate", "profile": profile, "scenario": scenario,
            "frontend": frontend, "delta_m": delta, "seeds": [r["seed"] for r in rows],
        }  # fmt: skip
        for key, *_ in METRICS:
            record[key] = summarize(_value(r, key) for r in rows)
        aggregates.append(record)
    return SeedStatistics(runs, aggregates, _comparisons(cells))


def _comparisons(cells: dict[tuple, list[dict]]) -> list[dict]:
    groups: dict[tuple, dict[str, dict]] = {}
    for (profile, scenario, frontend, delta), rows in cells.items():
        groups.setdefault((profile, scenario, delta), {})[frontend] = {r["seed"]: r for r in rows}
    out = []
    for (profile, scenario, delta), by_frontend in groups.items():
        for a, b in combinations(by_frontend, 2):
            for key, *_ in METRICS:
                va = {s: _value(r, key) for s, r in by_frontend[a].items()}
                vb = {s: _value(r, key) for s, r in by_frontend[b].items()}
                seeds = sorted(s for s in va if va[s] is not None and vb.get(s) is not None)
                out.append({
                    "kind": "comparison", "profile": profile, "scenario": scenario,
                    "delta_m": delta, "metric": key, "a": a, "b": b, "seeds": seeds,
                    **paired([va[s] for s in seeds], [vb[s] for s in seeds]),
                })  # fmt: skip
    return out


def ate_delta_m(records: list[dict]) -> float:
    """The Δ whose records show the ATE: it does not depend on Δ, so the tables show it once,
    with the Δ that has it for the most seeds (a run shorter than Δ has none), the larger on a
    tie. ``records``: per-seed or aggregate ones."""

    def count(r: dict) -> int:
        v = r.get("ate_m")
        return v["n"] if isinstance(v, dict) else int(_value(r, "ate_m") is not None)

    counts: dict[float, int] = {}
    for r in records:
        counts[r["delta_m"]] = counts.get(r["delta_m"], 0) + count(r)
    return max(counts, key=lambda d: (counts[d], d))


# --- results.md -------------------------------------------------------------------------------
def _num(x: float | None, decimals: int) -> str:
    if x is None:
        return "–"
    if x != 0 and abs(x) < 0.5 * 10.0**-decimals:
        return f"{x:.1e}"  # a spread too small for the table's decimals
    return f"{x:.{decimals}f}"


def _spread(agg: dict | None, key: str, decimals: int, n_seeds: int) -> str:
    """``mean ± std, min–max, CI low–high`` of ``agg[key]`` (and its seeds when short of some)."""
    s = agg[key] if agg else None
    if not s or s["n"] == 0:
        return "–"
    if s["n"] < 2:
        return f"{_num(s['mean'], decimals)} (1 seed)"
    mean, std, lo, hi, ci_lo, ci_hi = (
        _num(v, decimals) for v in (s["mean"], s["std"], s["min"], s["max"], *s["ci95"])
    )
    short = f" ({s['n']} seeds)" if s["n"] < n_seeds else ""
    return f"{mean} ± {std}, {lo}–{hi}, CI {ci_lo}–{ci_hi}{short}"


def _repeatability(agg: dict | None, metrics) -> str:
    """Each metric's standard deviation with its unit and coefficient of variation."""
    if agg is None:
        return "–"
    parts = []
    for key, _, unit, decimals in metrics:
        s = agg[key]
        if s["std"] is None:
            parts.append("–")
        else:
            cv = f" ({100 * s['std'] / abs(s['mean']):.0f} %)" if s["mean"] else ""
            parts.append(f"{_num(s['std'], decimals)} {unit}{cv}")
    return " / ".join(parts)


def _versus(c: dict | None) -> str:
    """``wins–losses (ties), p``."""
    if c is None or c["n"] == 0:
        return "–"
    ties = f" ({c['ties']} tied)" if c["ties"] else ""
    p = "no test" if c["wilcoxon_p"] is None else f"p {c['wilcoxon_p']:.3g}"
    return f"{c['a_better']}–{c['b_better']}{ties}, {p}"


def _markdown(aggregates: list[dict], comparisons: list[dict]) -> str:
    from slamgym.evaluation.bench import _render  # the bench's own table layout

    seeds = sorted({s for r in aggregates for s in r["seeds"]})
    deltas = sorted({r["delta_m"] for r in aggregates}, reverse=True)
    scenarios = list(dict.fromkeys(r["scenario"] for r in aggregates))
    frontends = list(dict.fromkeys(r["frontend"] for r in aggregates))
    index = {(r["scenario"], r["frontend"], r["delta_m"]): r for r in aggregates}
    ate_delta = ate_delta_m(aggregates)
    shown = {d: [m for m in METRICS if m[0] != "ate_m" or d == ate_delta] for d in deltas}
    # the tables' order: ATE first (once), then RTE and RRE at each Δ
    columns = [(ate_delta, METRICS[0])] + [(d, m) for d in deltas for m in METRICS[1:]]

    def table(delta: float, cell, *args) -> str:
        """Front-ends by scenarios, each cell ``cell(aggregate, *args)``."""
        rows = [
            [fe, *(cell(index.get((sc, fe, delta)), *args) for sc in scenarios)] for fe in frontends
        ]
        return _render([["front-end", *scenarios], *rows], markdown=True)

    parts = [
        f"## Statistics over seeds {', '.join(map(str, seeds))} (n = {len(seeds)})",
        "Each front-end's error over the seeds: mean ± standard deviation (the sample's), "
        "min–max, and the 95 % confidence interval of the mean (Student t).",
    ]
    for d, (key, name, unit, decimals) in columns:
        where = "" if key == "ate_m" else f", Δ = {d:g} m"
        cells = table(d, _spread, key, decimals, len(seeds))
        parts.append(f"### {name} ({unit}){where}\n\n{cells}")
    for d in deltas:
        names = " / ".join(m[1] for m in shown[d])
        parts.append(
            f"### Repeatability, Δ = {d:g} m: the standard deviation of {names} over the seeds "
            f"(coefficient of variation)\n\n{table(d, _repeatability, shown[d])}"
        )
    parts.append(_comparison_table(comparisons, columns, _render))
    return "\n\n".join(parts)


def _comparison_table(comparisons: list[dict], columns: list, render) -> str:
    head = "### Paired comparisons over the same seeds"
    if not comparisons:
        return f"{head}\n\nOne front-end: nothing to compare."
    index = {(c["scenario"], c["a"], c["b"], c["delta_m"], c["metric"]): c for c in comparisons}
    labels = [m[1] if m[0] == "ate_m" else f"{m[1]} Δ {d:g}" for d, m in columns]
    rows = [["scenario", "A vs B", *labels]]
    for sc, a, b in dict.fromkeys((c["scenario"], c["a"], c["b"]) for c in comparisons):
        cells = (_versus(index.get((sc, a, b, d, m[0]))) for d, m in columns)
        rows.append([sc, f"{a} vs {b}", *cells])
    return (
        f"{head}\n\nSeeds on which A had the lower error – seeds on which B had (ties), and the "
        "two-sided Wilcoxon signed-rank p-value. With n seeds p cannot fall below 2^(1−n) (0.25 "
        f"for 3, 0.0625 for 5); below {MIN_PAIRED_SEEDS} paired seeds, or with every difference "
        f"zero, there is no test.\n\n{render(rows, markdown=True)}"
    )
