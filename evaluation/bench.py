"""``slamgym bench``: every front-end on every scenario, scored like the seed's Tables 4.1 / 4.2.

Each (scenario, seed) is one simulation (scripted teleop for ``laps`` laps) feeding all
front-ends through :class:`~slamgym.evaluation.wrappers.SlamEvaluation`; the simulations run in
parallel worker processes, or as Ray tasks (``ray``, see ``slamgym.evaluation.ray_runner``),
each front-end made there from its name (``bench_grid``). Each run is saved as it finishes and
the tables are written from the saved runs, so a bench can be resumed (``bench_runs``).
Results are scored at Δ = 10 m (Table 4.1, SLAM) and Δ = 1 m (Table 4.2, odometry).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import platform
import re
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from slamgym.evaluation.bench_tables import (  # noqa: F401  (re-exported: the bench's API)
    DELTAS,
    _column,
    _render,
    bench_command,
    format_tables,
    markdown_tables,
    table,
)

RECORD_FIELDS = (
    "scenario",
    "frontend",
    "seed",
    "profile",
    "delta_m",
    "ate_m",
    "rte_pct",
    "rre_deg_per_m",
    "coverage",
    "distance_m",
    "seconds_per_scan",
    "loop_closures",  # closures accepted (front-ends with loop closure, else null)
    "false_closures",  # of those, off the ground truth by > 0.5 m or > 5 deg
    "error",  # why a metric could not be computed (e.g. a path shorter than Δ), else null
)
SWEEP_FIELDS = ("sweep", "sweep_value")  # a sweep's records: the condition and its value


@dataclass(frozen=True)
class BenchConfig:
    scenarios: tuple[str, ...]
    frontends: tuple[str, ...]
    laps: float = 2.0
    seed: int = 0
    workers: int = 2
    out: str = "bench_results"
    seeds: tuple[int, ...] = ()  # the seed axis of the grid; empty = (seed,)
    ray: str | None = None  # run on Ray: "local" starts one here, else a cluster address
    profile: str = "realistic"  # the envs' realism profile (slamgym.realism)
    variation: str = "seeded"  # what a seed varies (slamgym.envs.variation)
    sweep: str | None = None  # a scenario condition to sweep (slamgym.envs.conditions)
    sweep_values: tuple = ()  # its values: the grid's third axis

    @property
    def seed_list(self) -> tuple[int, ...]:
        return tuple(self.seeds) or (self.seed,)

    def grid(self) -> list[tuple[str, int, dict]]:
        """Every run: (scenario, seed, conditions), conditions ``{sweep: value}`` or ``{}``."""
        values = [{self.sweep: v} for v in self.sweep_values] if self.sweep else [{}]
        return [(s, seed, c) for s in self.scenarios for c in values for seed in self.seed_list]


def run_scenario(
    scenario: str,
    frontends: tuple[str, ...],
    laps: float,
    seed: int,
    slot: int,
    profile: str = "realistic",
    variation: str = "seeded",
    conditions: dict | None = None,
    on_step=None,
    viewer=None,
):
    """One simulation of ``scenario`` (realism ``profile``, seed ``variation``, scenario
    ``conditions`` as env keywords) feeding every front-end (names, made here); picklable
    results. ``on_step(obs, info)`` sees every step; without it a tqdm bar at ``slot`` shows
    the run's progress. ``viewer``: a
    :class:`~slamgym.evaluation.viewer.RerunLog` the run is logged to (in this process)."""
    from slamgym.agents.episode import run_route_episode
    from slamgym.envs.scenarios import get_scenario
    from slamgym.evaluation.wrappers import SlamEvaluation

    def evaluate(env):  # the names are resolved here, in the worker (plug-ins included)
        env = SlamEvaluation(env, frontends, delta_m=DELTAS[0])
        return env if viewer is None else viewer.attach(env)

    progress, on_reset, step = on_step is None, None, on_step
    if viewer is not None:
        on_reset = viewer.log

        def step(obs, info):
            viewer.log(obs, info)
            if on_step is not None:
                on_step(obs, info)

    name = get_scenario(scenario).name
    conditions = dict(conditions or {})
    wall = time.perf_counter()
    env_kwargs = {"profile": profile, "variation": variation, **conditions}
    ep = run_route_episode(
        name, laps, seed, env_kwargs=env_kwargs,
        wrap=evaluate, on_reset=on_reset, on_step=step, progress=progress,
        desc=f"{name:<18}",
        position=slot,
    )  # fmt: skip
    result = episode_result(ep.env, name, seed, ep.env.frontends, ep.info, wall)
    result["laps_completed"] = ep.laps_completed
    result["conditions"] = conditions  # as asked (a scenario's own value included)
    for record in result["records"]:
        record["profile"] = profile
    unit = ep.env.unwrapped.unit
    result["unit"] = None if unit is None else unit.as_dict()
    result["draws"] = ep.env.unwrapped.episode_draws.as_dict()  # the run the seed drew
    return result


def episode_result(env, scenario: str, seed: int, frontends: dict, info: dict, wall: float):
    """The picklable result of one finished ``SlamEvaluation`` episode: records at every Δ,
    trajectories, front-end configurations, sim and wall time (``wall``: perf_counter at start).
    """
    records = [
        {"scenario": scenario, "frontend": name, "seed": seed, "delta_m": delta, **score}
        for delta in DELTAS
        for name, score in env.score(delta).items()
    ]
    gt, estimates = env.trajectories()
    return {
        "scenario": scenario,
        "seed": seed,
        "records": records,
        "ground_truth": (gt.stamps, gt.poses),
        "estimates": {n: (t.stamps, t.poses) for n, t in estimates.items()},
        "configs": {n: fe.config() for n, fe in frontends.items()},
        "sim_seconds": float(info["time"]),
        "wall_seconds": time.perf_counter() - wall,
    }


def run_bench(
    config: BenchConfig, resume: bool = False, progress: bool = True, viewer=None
) -> list[dict]:
    """Run the grid, saving each run as it finishes, then write the tables from all the saved
    runs; return them in the grid's order (as ``run_scenario`` returns them, the trajectories
    read back from their TUM files).

    ``resume``: keep the runs already saved in ``config.out`` (their settings must be this
    config's, else :class:`~slamgym.evaluation.bench_runs.ResumeError`) and run only the rest;
    without it the bench starts over. Ctrl-C stops the workers and raises KeyboardInterrupt.
    ``viewer``: a :class:`~slamgym.evaluation.viewer.RerunLog` the run is logged to; only for
    a grid of one run, not on Ray (it runs in this process).
    """
    from slamgym.envs.scenarios import get_scenario
    from slamgym.evaluation import bench_runs
    from slamgym.evaluation.bench_grid import GridProgress, run_grid

    out = Path(config.out)
    out.mkdir(parents=True, exist_ok=True)
    if config.sweep:
        from slamgym.evaluation.sweep import check_sweep

        check_sweep(config.scenarios, config.sweep)
    grid = config.grid()
    if resume:
        finished = bench_runs.finished_runs(out, config, grid)
        bench_runs.remove_temp_files(out)
    else:
        bench_runs.clear_runs(out)
        finished = {}
    todo = [run for i, run in enumerate(grid) if i not in finished]
    jobs = [
        (s, config.frontends, config.laps, seed, i, config.profile, config.variation, cond)
        for i, (s, seed, cond) in enumerate(todo)
    ]
    expected = [get_scenario(s).table_duration_s * config.laps / 2.0 for s, _, _ in todo]
    workers = max(1, min(config.workers, len(jobs)))
    start = time.perf_counter()
    bar = GridProgress(expected, len(finished), len(grid), enabled=progress)
    try:
        with contextlib.closing(run_grid(jobs, workers, bar, config.ray, viewer)) as runs:
            for _, result in runs:
                bench_runs.save_run(out, config, result)
    finally:
        bar.close()
    results = [bench_runs.load_run(out, bench_runs.run_path(out, *run)) for run in grid]
    write_tables(out, config, results, time.perf_counter() - start)
    return results


# --- outputs --------------------------------------------------------------------------------
def _atomic_write(path: Path, text: str) -> None:
    from slamgym.evaluation.bench_runs import atomic_write_text

    atomic_write_text(path, text)


def write_outputs(out: Path, config: BenchConfig, results: list[dict], wall: float) -> None:
    """Every output file: each run's TUM files and plot, then the tables over all runs."""
    for res in results:
        write_run_files(out, config, res)
    write_tables(out, config, results, wall)


def write_tables(out: Path, config: BenchConfig, results: list[dict], wall: float) -> None:
    """results.json/.csv/.md, config.json, the error plot and (several seeds) the statistics
    over all ``results``."""
    from slamgym.evaluation import sweep
    from slamgym.evaluation.statistics import seed_statistics

    fields = RECORD_FIELDS + (SWEEP_FIELDS if config.sweep else ())
    records = table_records(config, results)
    if config.sweep:  # the sweep's own statistics, per value: seed_statistics would pool them
        extra = sweep.sweep_records(config, results, records)
        more_md = "\n\n" + sweep.markdown(config, extra)
    else:
        stats = seed_statistics(records)  # over the seeds; nothing with one seed
        extra, more_md = stats.records(), stats.markdown()
    _atomic_write(out / "results.json", json.dumps(records + extra, indent=2))
    csv = [",".join(fields)] + [
        ",".join("" if r[k] is None else str(r[k]) for k in fields) for r in records
    ]
    _atomic_write(out / "results.csv", "\n".join(csv) + "\n")
    _atomic_write(out / "results.md", markdown_tables(records, config) + more_md + "\n")
    resolved = {
        "bench": asdict(config),
        "deltas_m": DELTAS,
        "frontends": {res["scenario"]: res["configs"] for res in results},
        "runs": {
            _run_key(config, res): {
                "sim_seconds": res["sim_seconds"],
                "wall_seconds": res["wall_seconds"],
                "laps_completed": res["laps_completed"],
                "unit": res.get("unit"),  # the robot's drawn calibration (realistic profile)
                "draws": res.get("draws"),  # its start offset, driver and walks (variation)
                "conditions": res.get("conditions") or {},  # the swept scenario condition
            }
            for res in results
        },
        "wall_seconds": wall,
        "versions": _versions(),
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform()},
    }
    _atomic_write(out / "config.json", json.dumps(resolved, indent=2, default=_plain))
    from slamgym.evaluation.plots import plot_error_vs_distance

    _atomic_plot(plot_error_vs_distance, results, out / "error_vs_distance.png")
    if config.sweep:
        sweep.plot(config, extra, out)
    else:
        stats.plot(out)


def table_records(config: BenchConfig, results: list[dict]) -> list[dict]:
    """The runs' records as the tables hold them: ``RECORD_FIELDS`` (and a sweep's
    ``SWEEP_FIELDS``), plain JSON values."""
    return [
        {k: _plain(r.get(k)) for k in RECORD_FIELDS} | _sweep_fields(config, res)
        for res in results
        for r in res["records"]
    ]


def _sweep_fields(config: BenchConfig, res: dict) -> dict:
    if not config.sweep:
        return {}
    return {"sweep": config.sweep, "sweep_value": res["conditions"][config.sweep]}


def write_run_files(out: Path, config: BenchConfig, res: dict) -> dict:
    """One run's TUM files and top-view plot; ``{"ground_truth": path, "estimates": {name:
    path}}``. A front-end's file is named after it, ':' and the like replaced by '_'."""
    from slamgym.evaluation.plots import plot_trajectories
    from slamgym.trajectory import Trajectory, write_tum

    folder = _folder(out, config, res)
    folder.mkdir(parents=True, exist_ok=True)
    files = {"ground_truth": folder / "ground_truth.tum", "estimates": {}}
    write_tum(Trajectory(*res["ground_truth"]), files["ground_truth"])
    for name, (stamps, poses) in res["estimates"].items():
        path = files["estimates"][name] = folder / (re.sub(r"[^\w.-]", "_", name) + ".tum")
        write_tum(Trajectory(stamps, poses), path)
    _atomic_plot(plot_trajectories, res, folder / "trajectories.png")
    return files


def _atomic_plot(plot, data, path: Path) -> None:
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")  # matplotlib: .png
    try:
        plot(data, tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _folder(out: Path, config: BenchConfig, res: dict) -> Path:
    """``out/<scenario>``; ``out/<scenario>/seed_<n>`` when the grid has several seeds; a
    sweep's ``out/<scenario>/<name>=<value>[/seed_<n>]``."""
    return out / _run_key(config, res)


def _run_key(config: BenchConfig, res: dict) -> str:
    from slamgym.evaluation.sweep import label

    parts = [res["scenario"]]
    if config.sweep:
        parts.append(label(config.sweep, res["conditions"][config.sweep]))
    if len(config.seed_list) > 1:
        parts.append(f"seed_{res['seed']}")
    return "/".join(parts)


def _plain(value):
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None  # JSON has no NaN: a missing figure is null (its reason is in "error")
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, tuple):
        return list(value)
    return value


def _versions() -> dict:
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for pkg in ("slamgym", "mujoco", "gymnasium", "numpy", "open3d", "kiss-icp"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = None
    return out
