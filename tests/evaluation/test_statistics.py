"""Statistics over seeds, against numbers worked out by hand; and the bench writing them."""

import json
import math

import numpy as np
import pytest

from slamgym.evaluation.bench import BenchConfig, run_bench
from slamgym.evaluation.statistics import MIN_PAIRED_SEEDS, paired, seed_statistics, summarize

SEEDS = range(6)
# per seed: front-end "a" and "b" on scenario "S"; "c" has a value on seed 0 only
ATE = {"a": [1, 2, 3, 4, 5, 6], "b": [2, 4, 6, 8, 0, 12], "c": [1.5] + [None] * 5}
RTE = {"a": [1.0] * 6, "b": [2.0] * 6, "c": [None] * 6}  # a lower on every seed
RRE = {"a": [0.1] * 6, "b": [0.1] * 6, "c": [None] * 6}  # a tie on every seed


def _records() -> list[dict]:
    return [
        {
            "scenario": "S",
            "frontend": fe,
            "seed": seed,
            "profile": "ideal",
            "delta_m": 10.0,
            "ate_m": ATE[fe][seed],
            "rte_pct": RTE[fe][seed],
            "rre_deg_per_m": RRE[fe][seed],
        }  # fmt: skip
        for fe in ("a", "b", "c")
        for seed in SEEDS
    ]


def _find(records, **where):
    (hit,) = [r for r in records if all(r.get(k) == v for k, v in where.items())]
    return hit


def test_summary_mean_std_min_max_and_t_interval():
    s = summarize([1, 2, 3, 4, 5, 6])
    # mean 3.5; sample variance 17.5 / 5 = 3.5; t(0.975, 5) = 2.570582 (tables)
    half = 2.570582 * math.sqrt(3.5) / math.sqrt(6)
    assert s["n"] == 6 and s["mean"] == 3.5 and s["min"] == 1 and s["max"] == 6
    assert s["std"] == pytest.approx(math.sqrt(3.5), rel=1e-12)
    assert s["ci95"] == pytest.approx([3.5 - half, 3.5 + half], rel=1e-6)
    assert summarize([2.0, None, math.nan]) == {
        "n": 1, "mean": 2.0, "std": None, "min": 2.0, "max": 2.0, "ci95": None,
    }  # fmt: skip
    assert summarize([])["mean"] is None


def test_paired_wins_and_wilcoxon_p_by_hand():
    # a - b = -1, -2, -3, -4, +5, -6: a lower on 5 seeds; the positive ranks sum to W+ = 5.
    # Of the 2^6 = 64 sign patterns, 10 have a rank sum <= 5 ({}, {1}, {2}, {3}, {1,2}, {4},
    # {1,3}, {5}, {1,4}, {2,3}): two-sided p = 2 * 10 / 64.
    c = paired(ATE["a"], ATE["b"])
    assert (c["n"], c["a_better"], c["b_better"], c["ties"]) == (6, 5, 1, 0)
    assert c["wilcoxon_p"] == pytest.approx(20 / 64, rel=1e-12)
    assert c["median_difference"] == -2.5 and c["p_floor"] == 2.0**-5
    # a lower everywhere: the most extreme pattern of 64, both tails
    assert paired(RTE["a"], RTE["b"])["wilcoxon_p"] == pytest.approx(2 / 64, rel=1e-12)
    tied = paired(RRE["a"], RRE["b"])
    assert tied["wilcoxon_p"] is None and tied["ties"] == 6 and "zero" in tied["note"]
    short = paired([1.0], [2.0])
    assert short["wilcoxon_p"] is None and f"fewer than {MIN_PAIRED_SEEDS}" in short["note"]


def test_aggregates_comparisons_and_tables_of_a_grid():
    stats = seed_statistics(_records())
    json.dumps(stats.records(), allow_nan=False)  # plain JSON
    a = _find(stats.aggregates, frontend="a")
    assert a["kind"] == "aggregate" and a["seeds"] == list(SEEDS)
    assert a["ate_m"]["mean"] == 3.5 and a["rte_pct"]["std"] == 0.0
    c = _find(stats.aggregates, frontend="c")
    assert c["ate_m"]["n"] == 1 and c["ate_m"]["std"] is None and c["rte_pct"]["n"] == 0
    assert len(stats.comparisons) == 3 * 3  # pairs ab, ac, bc x three metrics
    ab = _find(stats.comparisons, a="a", b="b", metric="ate_m")
    assert ab["wilcoxon_p"] == pytest.approx(20 / 64) and ab["seeds"] == list(SEEDS)
    ac = _find(stats.comparisons, a="a", b="c", metric="ate_m")
    assert ac["seeds"] == [0] and ac["wilcoxon_p"] is None
    md = stats.markdown()
    assert "## Statistics over seeds 0, 1, 2, 3, 4, 5 (n = 6)" in md
    assert "3.500 ± 1.871, 1.000–6.000, CI 1.537–5.463" in md  # a's ATE
    assert "1.500 (1 seed)" in md  # c's
    assert "| S        | a vs b | 5–1, p 0.312 | 6–0, p 0.0312 | 0–0 (6 tied), no test |" in md
    assert "1.871 m (53 %)" in md  # the repeatability table: a's ATE σ and σ / mean


def test_one_seed_gives_no_statistics():
    one = [r for r in _records() if r["seed"] == 0]
    stats = seed_statistics(one)
    assert stats.records() == [] and stats.markdown() == ""


def test_bench_over_three_seeds_writes_the_statistics(tmp_path):
    config = BenchConfig(
        scenarios=("Static",), frontends=("wheel",), laps=0.02, seeds=(0, 1, 2), workers=1,
        out=str(tmp_path),
    )  # fmt: skip
    run_bench(config)
    records = json.loads((tmp_path / "results.json").read_text())
    runs = [r for r in records if "kind" not in r]
    assert len(runs) == 3 * 2  # seeds x deltas
    ate = [r["ate_m"] for r in runs if r["delta_m"] == 1.0]  # 5 m: too short for Δ = 10 m
    distance = [r["distance_m"] for r in runs if r["delta_m"] == 1.0]
    assert len(set(ate)) == 3 and len(set(distance)) == 3  # three runs, not one run's noise
    (agg,) = [r for r in records if r.get("kind") == "aggregate" and r["delta_m"] == 1.0]
    assert agg["seeds"] == [0, 1, 2] and agg["ate_m"]["n"] == 3
    assert agg["ate_m"]["mean"] == pytest.approx(np.mean(ate))
    assert agg["ate_m"]["std"] == pytest.approx(np.std(ate, ddof=1))
    assert "## Statistics over seeds 0, 1, 2 (n = 3)" in (tmp_path / "results.md").read_text()
    assert (tmp_path / "Static" / "box_plot.png").stat().st_size > 10_000
    runs_json = json.loads((tmp_path / "config.json").read_text())["runs"]
    offsets = {tuple(run["draws"]["start_offset"]) for run in runs_json.values()}
    assert len(offsets) == 3
