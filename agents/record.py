"""``slamgym record``: one scripted-teleop episode written to a rosbag2 bag as it runs.

The bag writer and the layout of a recording are :mod:`slamgym.rosbag.record`; this module
drives the episode (:func:`~slamgym.agents.episode.run_route_episode`) and feeds the writer.
"""

from __future__ import annotations

import os
from pathlib import Path

from slamgym.agents.episode import make_route_env, run_route_episode
from slamgym.envs.scenarios import get_scenario
from slamgym.rosbag.errors import BagError
from slamgym.rosbag.record import BagRecorder, RecordSummary


def record_episode(
    env, out, *, seed: int = 0, metadata: dict | None = None, progress: bool = True
) -> RecordSummary:
    """Drive ``env`` (a SlamEnv, possibly wrapped, e.g. by SlamEvaluation) for one episode with
    the scripted teleop and record it to ``out``; ``env`` stays open."""
    recorder = BagRecorder(env, out, {"seed": seed, **(metadata or {})})
    recorder.start()
    try:
        ep = run_route_episode(
            env,
            seed=seed,
            on_reset=recorder.reset,
            on_step=recorder.step,
            progress=progress,
            desc=Path(out).name,
        )
        return recorder.finish(
            {
                "laps_completed": ep.laps_completed,
                "terminated": ep.terminated,
                "truncated": ep.truncated,
            }
        )
    except BaseException:
        recorder.abort()
        raise


def record(
    scenario: str,
    out: str | os.PathLike,
    *,
    laps: float = 2.0,
    seed: int = 0,
    camera: bool = False,
    progress: bool = True,
    profile: str = "realistic",
    variation: str = "seeded",
) -> RecordSummary:
    """Record ``laps`` laps of ``scenario`` (scripted teleop, episode ``seed``, realism
    ``profile``, ``variation``) to ``out``."""
    spec = get_scenario(scenario)
    out = Path(out)
    if out.exists():  # before the simulator is built
        raise BagError(f"{out} exists; not overwriting it (choose another OUT)")
    env = make_route_env(spec.name, laps, camera=camera, profile=profile, variation=variation)
    try:
        return record_episode(
            env, out, seed=seed, metadata={"scenario": spec.name, "laps": laps}, progress=progress
        )
    finally:
        env.close()
