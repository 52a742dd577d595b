"""The bench's tables: Table 4.1-style (Δ = 10 m) and 4.2-style (Δ = 1 m) cells of ATE / RTE
/ RRE, the ms-per-scan and loop-closure tables, and the command line that wrote them, as text
or markdown."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from slamgym.evaluation.bench import BenchConfig

DELTAS = (10.0, 1.0)  # m: Table 4.1's and Table 4.2's


def _column(r: dict, seeds: set) -> str:
    """A table column: the scenario, with a sweep's value, and its seed when the records hold
    several seeds."""
    name = r["scenario"]
    if r.get("sweep") is not None:
        name += f" {r['sweep']}={r['sweep_value']:g}"
    return name if len(seeds) <= 1 else f"{name} s{r.get('seed')}"


def _cell(r: dict | None, with_ate: bool) -> str:
    from slamgym.evaluation.wrappers import FAILED

    if r is not None and (r.get("error") or "").startswith(FAILED):
        return "failed"
    if r is None or r.get("rte_pct") is None or not math.isfinite(r["rte_pct"]):
        return "–"
    parts = [f"{r['ate_m']:.3f}"] if with_ate else []
    parts += [f"{r['rte_pct']:.2f} %", f"{r['rre_deg_per_m']:.3f} °/m"]
    return " / ".join(parts)


def table(records: list[dict], delta: float, with_ate: bool) -> list[list[str]]:
    seeds = {r.get("seed") for r in records}
    scenarios = list(dict.fromkeys(_column(r, seeds) for r in records))
    frontends = list(dict.fromkeys(r["frontend"] for r in records))
    index = {(_column(r, seeds), r["frontend"]): r for r in records if r["delta_m"] == delta}
    rows = [["front-end", *scenarios]]
    for fe in frontends:
        rows.append([fe, *(_cell(index.get((s, fe)), with_ate) for s in scenarios)])
    return rows


def _render(rows: list[list[str]], markdown: bool) -> str:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = []
    for k, row in enumerate(rows):
        cells = [c.ljust(w) for c, w in zip(row, widths)]
        lines.append(("| " + " | ".join(cells) + " |") if markdown else "  ".join(cells))
        if k == 0:
            sep = ["-" * w for w in widths]
            lines.append(("| " + " | ".join(sep) + " |") if markdown else "  ".join(sep))
    return "\n".join(lines)


def format_tables(records: list[dict], markdown: bool = False) -> str:
    t41 = _render(table(records, 10.0, with_ate=True), markdown)
    t42 = _render(table(records, 1.0, with_ate=False), markdown)
    head1 = "Table 4.1-style (Δ = 10 m): ATE m / RTE % / RRE °/m"
    head2 = "Table 4.2-style (Δ = 1 m): RTE % / RRE °/m"
    if markdown:
        return f"### {head1}\n\n{t41}\n\n### {head2}\n\n{t42}"
    return f"{head1}\n{t41}\n\n{head2}\n{t42}"


def bench_command(config: BenchConfig) -> str:
    """The ``slamgym bench`` command line that runs ``config``'s grid."""
    parts = [
        "slamgym bench",
        f"--scenarios {','.join(config.scenarios)}",
        f"--frontends {','.join(config.frontends)}",
        f"--laps {config.laps:g}",
        f"--seeds {','.join(map(str, config.seeds))}" if config.seeds else f"--seed {config.seed}",
        f"--profile {config.profile}",
    ]
    if config.variation != "seeded":
        parts.append(f"--variation {config.variation}")
    if config.sweep:
        parts.append(f"--sweep {config.sweep}={','.join(f'{v:g}' for v in config.sweep_values)}")
    return " ".join(parts)


def markdown_tables(records: list[dict], config: BenchConfig) -> str:
    seeds = {r.get("seed") for r in records}
    speed = _render(
        [["front-end", *dict.fromkeys(_column(r, seeds) for r in records)]]
        + [
            [fe]
            + [
                f"{1e3 * r['seconds_per_scan']:.1f}"
                for r in records
                if r["frontend"] == fe and r["delta_m"] == DELTAS[0]
            ]
            for fe in dict.fromkeys(r["frontend"] for r in records)
        ],
        markdown=True,
    )
    closing = [
        fe
        for fe in dict.fromkeys(r["frontend"] for r in records)
        if any(r["frontend"] == fe and r.get("loop_closures") is not None for r in records)
    ]
    closures = _render(
        [["front-end", *dict.fromkeys(r["scenario"] for r in records)]]
        + [
            [fe]
            + [
                "–"
                if r.get("loop_closures") is None
                else f"{r['loop_closures']} ({r['false_closures']} false)"
                for r in records
                if r["frontend"] == fe and r["delta_m"] == DELTAS[0]
            ]
            for fe in closing
        ],
        markdown=True,
    )
    laps = "1 lap" if config.laps == 1 else f"{config.laps:g} laps"
    seeds = ", ".join(map(str, config.seed_list))
    return (
        f"# slamgym bench: {laps}, seed {seeds}, {config.profile} profile\n\n"
        f"Written by `{bench_command(config)}`.\n\n"
        + format_tables(records, markdown=True)
        + f"\n\n### ms per scan\n\n{speed}"
        + (f"\n\n### loop closures accepted (false)\n\n{closures}" if closing else "")
    )
