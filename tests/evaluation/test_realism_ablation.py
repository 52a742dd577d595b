"""benchmarks/realism_ablation.py's tables and arguments (the runs themselves are benchmarks)."""

import pytest
from bench_scripts import load_script

ablation = load_script("realism_ablation")


def _row(profile, seed, ate, rte, rre, wheel):
    return {
        "profile": profile,
        "seed": seed,
        "kiss_ate_m": ate,
        "kiss_rte_pct": rte,
        "kiss_rre_deg_per_m": rre,
        "wheel_rte_1m_pct": wheel,
    }


def _cells(text, title, profile):
    """The cells of ``profile``'s row in the table under the line starting with ``title``."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(title))
    for line in lines[start:]:
        if line.startswith(f"| {profile} |"):
            return [c.strip() for c in line.strip("|").split("|")]
    raise AssertionError(f"no row {profile} under {title!r}")


def test_several_seeds_give_the_spread_and_each_effects_paired_difference():
    rows = [
        _row("realistic", 0, 0.040, 0.45, 0.030, 1.30),
        _row("realistic-floor", 0, 0.050, 0.40, 0.025, 1.20),
        _row("realistic", 1, 0.044, 0.49, 0.034, 1.40),
        _row("realistic-floor", 1, 0.052, 0.45, 0.031, 1.25),
    ]
    text = ablation.table(rows, "Static", 1.0, [0, 1])
    assert text.startswith("Realism ablation: Static, 1 lap(s), seeds 0, 1")
    assert _cells(text, "| profile | seed", "realistic-floor")[:3] == [
        "realistic-floor",
        "0",
        "0.050",
    ]
    # mean ± sample std over the two seeds
    spread = _cells(text, "Mean ±", "realistic")
    assert spread[:3] == ["realistic", "2", "0.042 ± 0.003"]
    assert spread[5] == "1.35 ± 0.07"
    # the floor's row minus realistic on the same seed: ATE +0.010 and +0.008
    diff = _cells(text, "Each profile minus", "realistic-floor")
    assert diff[:3] == ["realistic-floor", "2", "+0.009 (+0.008 … +0.010)"]
    assert diff[5] == "-0.12 (-0.15 … -0.10)"
    with pytest.raises(AssertionError):
        _cells(text, "Each profile minus", "realistic")  # no difference of realistic from itself


def test_one_seed_is_the_plain_table():
    text = ablation.table([_row("realistic", 0, 0.04, 0.45, 0.03, 1.3)], "Static", 0.5, [0])
    assert "Mean ±" not in text and "minus" not in text
    assert _cells(text, "| profile | seed", "realistic")[2:] == ["0.040", "0.45", "0.030", "1.30"]


@pytest.mark.parametrize("bad", ["0,x", "", "1,1"])
def test_bad_seeds_name_the_value(bad):
    with pytest.raises(SystemExit, match="--seeds"):
        ablation.parse_seeds(bad)
