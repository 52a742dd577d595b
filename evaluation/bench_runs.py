"""A bench's finished runs on disk, so that a killed or interrupted bench can be resumed.

Each (scenario, seed) run is saved by the bench's parent process the moment it finishes:
first its TUM files and trajectory plot (as ``slamgym bench`` has always laid them out), then
``OUT/runs/<scenario>__seed<seed>.json`` (a sweep's: ``<scenario>__<name>=<value>__seed<seed>
.json``) with its records, front-end configurations, timings, the settings it ran with
(front-ends, laps, profile, variation, the swept condition) and the paths of its TUM files.
Every file is written to a temp file in its own folder and renamed over the final name
(``os.replace``), and the run file comes last: a run file that exists names a complete run,
and a killed bench loses only the runs in flight. ``slamgym bench --resume`` reuses the
finished runs whose settings match (:func:`finished_runs`), runs the rest, and writes the
tables from all of them.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import shlex
import tempfile
from pathlib import Path

import numpy as np

RUNS = "runs"  # the folder under OUT
SETTINGS = (
    "frontends",
    "laps",
    "profile",
    "variation",
    "sweep",
)  # what a bench must share with a run it reuses
RUN_KEYS = {"settings", "scenario", "seed", "records", "configs", "tum"}
METRICS = ("ate_m", "rte_pct", "rre_deg_per_m", "coverage", "distance_m", "n_poses")  # NaN-able


class ResumeError(ValueError):
    """Finished runs in the output folder that this bench cannot reuse (the message says why)."""


def run_path(
    out: str | os.PathLike, scenario: str, seed: int, conditions: dict | None = None
) -> Path:
    """The run file of (scenario, seed) under ``conditions`` (a sweep's ``{name: value}``)."""
    from slamgym.evaluation.sweep import label

    swept = "".join(f"__{label(k, v)}" for k, v in sorted((conditions or {}).items()))
    return Path(out) / RUNS / f"{scenario}{swept}__seed{seed}.json"


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to a temp file beside ``path``, then rename it over ``path``."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())  # the rename must not land before the data
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def settings(config) -> dict:
    """The settings a run of ``config`` (a ``BenchConfig``) is reusable under."""
    return {
        "frontends": list(config.frontends),
        "laps": config.laps,
        "profile": config.profile,
        "variation": config.variation,
        "sweep": config.sweep,
    }


def save_run(out: str | os.PathLike, config, result: dict) -> Path:
    """Write one finished run (``bench.run_scenario``'s result): its files, then its run file."""
    from slamgym.evaluation.bench import write_run_files

    out = Path(out)
    tum = write_run_files(out, config, result)
    conditions = result.get("conditions") or {}
    path = run_path(out, result["scenario"], result["seed"], conditions)
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = {
        "settings": settings(config),
        "scenario": result["scenario"],
        "seed": result["seed"],
        "records": result["records"],
        "configs": result["configs"],
        "sim_seconds": result["sim_seconds"],
        "wall_seconds": result["wall_seconds"],
        "laps_completed": result["laps_completed"],
        "unit": result.get("unit"),
        "draws": result.get("draws"),
        "conditions": conditions,
        "tum": {
            "ground_truth": tum["ground_truth"].relative_to(out).as_posix(),
            "estimates": {n: p.relative_to(out).as_posix() for n, p in tum["estimates"].items()},
        },
    }
    atomic_write_text(path, json.dumps(_jsonable(payload), indent=1, allow_nan=False))
    return path


def load_run(out: str | os.PathLike, path: str | os.PathLike) -> dict:
    """A saved run as ``bench.run_scenario`` returned it (trajectories read from its TUM files)."""
    from slamgym.trajectory import TrajectoryError, read_tum

    out, payload = Path(out), read_run(path)
    try:
        tum = payload["tum"]
        gt = read_tum(out / tum["ground_truth"])
        estimates = {n: read_tum(out / p) for n, p in tum["estimates"].items()}
    except (OSError, TrajectoryError) as exc:
        raise ResumeError(
            f"{path}: a TUM file of this finished run cannot be read ({exc}); start over with "
            "--force or choose another --out"
        ) from None
    result = {k: v for k, v in payload.items() if k not in ("settings", "tum")}
    result.setdefault("conditions", {})  # run files from before sweeps
    for record in result["records"]:  # JSON has no NaN: the run file holds null
        for key in METRICS:
            if key in record and record[key] is None:
                record[key] = math.nan
    result["ground_truth"] = (gt.stamps, gt.poses)
    result["estimates"] = {n: (t.stamps, t.poses) for n, t in estimates.items()}
    return result


def read_run(path: str | os.PathLike) -> dict:
    """A run file's JSON, checked to be one."""
    try:
        payload = json.loads(Path(path).read_text())
    except ValueError:
        payload = None
    if not isinstance(payload, dict) or not RUN_KEYS <= set(payload):
        raise ResumeError(
            f"{path} is not a run file slamgym bench wrote; move it away, or start over with "
            "--force"
        )
    return payload


def finished_runs(out: str | os.PathLike, config, grid) -> dict[tuple, Path]:
    """The runs of ``grid`` ((scenario, seed, conditions), ``BenchConfig.grid()``) already in
    ``out``, by their index in ``grid``.

    Raises :class:`ResumeError` naming the first run file whose settings are not ``config``'s.
    """
    want = settings(config)
    found, clashes = {}, []
    for i, run in enumerate(grid):
        path = run_path(out, *run)
        if not path.exists():
            continue
        have = read_run(path)["settings"]
        differ = [k for k in SETTINGS if have.get(k) != want[k]]
        if differ:
            clashes.append((path, have, differ))
        found[i] = path
    if clashes:
        path, have, differ = clashes[0]
        was = " ".join(_option(k, have.get(k)) for k in differ)
        asked = " ".join(_option(k, want[k]) for k in differ)
        more = f" (and {len(clashes) - 1} more run files)" if len(clashes) > 1 else ""
        raise ResumeError(
            f"{path}{more} was run with {was}, this bench asks for {asked}; resume with the "
            "settings it was run with, start over with --force, or choose another --out"
        )
    return found


def _option(key: str, value) -> str:
    if key == "frontends":
        return f"--frontends {','.join(value or [])}"
    if key == "laps":
        return f"--laps {value:g}" if isinstance(value, (int, float)) else f"--laps {value}"
    if key == "sweep":
        return "no --sweep" if value is None else f"--sweep {value}=..."
    return f"--{key} {value}"


def saved_runs(out: str | os.PathLike) -> list[Path]:
    """Every run file in ``out``, of this grid or not."""
    return sorted((Path(out) / RUNS).glob("*__seed*.json"))


def clear_runs(out: str | os.PathLike) -> None:
    """Forget the runs of an earlier bench in ``out`` (a bench that starts over)."""
    for path in saved_runs(out):
        path.unlink()


def remove_temp_files(out: str | os.PathLike) -> None:
    """The temp files a killed bench left (``.<name>.*.tmp``, never under a final name)."""
    for pattern in (".*.tmp", ".*.tmp.png"):
        for path in Path(out).rglob(pattern):
            path.unlink()


def resume_command(config) -> str:
    """The ``slamgym bench`` command line that resumes ``config``'s bench."""
    from slamgym.evaluation.bench import bench_command

    parts = [bench_command(config), f"--out {shlex.quote(str(config.out))}"]
    parts.append(f"--workers {config.workers}")
    if config.ray is not None:
        parts.append(f"--ray {shlex.quote(config.ray)}")
    return " ".join([*parts, "--resume"])


def _jsonable(value):
    """Plain JSON data; NaN and infinities become null (JSON has none)."""
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if value is None or isinstance(value, (str, int, float)):
        return value
    return str(value)  # a front-end's configuration may hold anything (a path, an enum)
