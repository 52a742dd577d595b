"""Argument types and options shared by the ``slamgym`` commands, and their output helpers.

The types import what they check against lazily, so ``slamgym --help`` stays quick.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

SCENARIO_NAMES = "Static, Dynamic, Ramp15, Ramp30, SymmetricCorridor, SlipperyZone"


def scenario_list(text: str) -> list[str]:
    from slamgym.envs.scenarios import SCENARIOS, get_scenario

    if text.lower() == "all":
        return list(SCENARIOS)
    try:
        return [get_scenario(s.strip()).name for s in text.split(",") if s.strip()]
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from exc


def frontend_name(text: str) -> str:
    """One front-end name, checked by resolving it as the bench's workers will: a registered
    name (the registry or an entry point of ``slamgym.frontends``) or ``package.module:factory``.
    """
    from slamgym.evaluation.frontends import FRONTENDS
    from slamgym.frontend import frontend_factory

    name = text.strip()
    if ":" in name:
        _working_directory_importable()
    try:
        frontend_factory(name, FRONTENDS)
    except ValueError as exc:  # UnknownFrontendError: says what is valid
        raise argparse.ArgumentTypeError(str(exc)) from None
    except Exception as exc:  # the module is there but importing it failed
        raise argparse.ArgumentTypeError(
            f"front-end {name!r} could not be loaded: {type(exc).__name__}: {exc}"
        ) from None
    return name


def _working_directory_importable() -> None:
    # `python -m` puts the working directory on sys.path, the `slamgym` script does not; a
    # "module:factory" next to the user must import here, and in the workers that inherit it.
    cwd = os.getcwd()
    if "" not in sys.path and cwd not in sys.path:
        sys.path.insert(0, cwd)


def frontend_list(text: str) -> list[str]:
    from slamgym.evaluation.frontends import BENCHMARK_FRONTENDS, FRONTENDS

    if text.lower() == "default":
        return list(BENCHMARK_FRONTENDS)
    if text.lower() == "all":
        return list(FRONTENDS)
    names = [frontend_name(t) for t in text.split(",")]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise argparse.ArgumentTypeError(f"front-end(s) {', '.join(twice)} named twice in {text!r}")
    return names


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a number > 0")
    return value


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a whole number >= 1")
    return value


def fraction(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a fraction in [0, 1]")
    return value


def seed_list(text: str) -> list[int]:
    try:
        seeds = [int(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r}: expected comma-separated integer seeds, e.g. 0,1,2"
        ) from None
    if not seeds or len(set(seeds)) != len(seeds):
        raise argparse.ArgumentTypeError(f"{text!r}: expected distinct integer seeds, e.g. 0,1,2")
    return seeds


def add_profile(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--profile",
        choices=("realistic", "ideal"),
        default="realistic",
        help="realism model: 'realistic' (default: each episode's robot has its own LiDAR, tyre "
        "and IMU errors, see docs/realism.md) or 'ideal' (nominal robot, Gaussian range noise)",
    )


def add_variation(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--variation",
        choices=("seeded", "none"),
        default="seeded",
        help="what a seed varies: 'seeded' (default: the start pose, the driver's speed and "
        "accelerations, the people's walks; see the env manual) or 'none' (the fixed run)",
    )


def add_scenarios(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--scenarios", type=scenario_list, default="all", help="comma-separated names or 'all'"
    )


def add_frontends(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--frontends",
        type=frontend_list,
        default="default",
        help="comma-separated names, 'default' (the eight benchmark systems: wheel, kiss-icp, "
        "lidar, lidar-inertial, lego-loam, vineslam, kiss-slam, slamgym-pgo) or 'all' (also the "
        "vineslam-<prior> variants and vineslam-pgo); a name may be an installed entry point of "
        "the group 'slamgym.frontends' or 'package.module:factory' (importable from here, e.g. "
        "examples.my_frontend:make)",
    )


def add_laps_and_seed(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--laps", type=positive_float, default=2.0, help="laps, fractions allowed (2, as the seed)"
    )
    p.add_argument("--seed", type=int, default=0, help="episode seed (0)")


def add_navigation_env(p: argparse.ArgumentParser) -> None:
    """The navigation env options of ``train`` and ``evaluate-policy``."""
    p.add_argument("--env", default="slamgym/Navigate-v0", help="navigation env id (Navigate-v0)")
    p.add_argument(
        "--scenario", type=scenario_list, help="scenario for slamgym/Navigate-v0 (Static)"
    )
    p.add_argument(
        "--pose-source",
        choices=("ground_truth", "slam"),
        default="ground_truth",
        help="where the goal's relative position comes from (ground_truth)",
    )
    p.add_argument(
        "--frontend",
        type=frontend_name,
        default="wheel",
        help="front-end for --pose-source slam: a name as --frontends takes (wheel)",
    )
    p.add_argument("--seed", type=int, default=0, help="seed (0)")


def add_rerun(p: argparse.ArgumentParser) -> None:
    """``--rerun [FILE]`` and ``--rerun-every N``: the run in the Rerun 3D viewer."""
    p.add_argument(
        "--rerun",
        nargs="?",
        const="",
        metavar="FILE",
        help="log the scans, the ground truth, the front-ends' trajectories and loop closures "
        "to the Rerun 3D viewer (extra 'viewer'): saved to FILE (.rrd; open it with `rerun "
        "FILE`), or without FILE to a viewer spawned here (needs a display); put it after the "
        "positional arguments or write --rerun=FILE",
    )
    p.add_argument(
        "--rerun-every",
        type=positive_int,
        default=10,
        metavar="N",
        help="with --rerun: log every Nth LiDAR scan (10: one per simulated second); the "
        "poses and trajectories are logged at every step",
    )


def open_viewer(args: argparse.Namespace, name: str):
    """The :class:`~slamgym.evaluation.viewer.RerunLog` that ``--rerun`` asks for, else None;
    rerun is imported only then. Raises ``ViewerError`` when it cannot be opened."""
    if args.rerun is None:
        return None
    from slamgym.evaluation.viewer import RerunLog

    return RerunLog(args.rerun or None, every=args.rerun_every, name=name)


def navigation_env_kwargs(args: argparse.Namespace) -> dict:
    """The ``gym.make`` keywords the navigation options ask for."""
    kwargs = {}
    if args.scenario is not None:
        kwargs["scenario"] = args.scenario[0]
    if args.pose_source != "ground_truth":
        kwargs["pose_source"] = args.pose_source
        kwargs["frontend"] = args.frontend
    return kwargs


def write_json(path: str | None, payload) -> None:
    if path is None:
        return
    target = Path(path)
    tmp = target.with_suffix(target.suffix + ".tmp")
    tmp.write_text(json.dumps(payload, indent=2, default=float))
    tmp.replace(target)  # never a half-written file under the final name
    print(f"wrote {target}")


def would_overwrite(path: Path, force: bool) -> bool:
    """True (after saying so on stderr) when ``path`` exists and ``--force`` was not given."""
    if path.exists() and not force:
        print(f"{path} exists; choose another --out or pass --force", file=sys.stderr)
        return True
    return False
