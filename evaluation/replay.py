"""``slamgym replay``: front-ends on a recorded bag, scored and tabulated as ``slamgym bench``.

The bag streams through :class:`~slamgym.envs.replay_env.BagReplayEnv` into
:class:`~slamgym.evaluation.wrappers.SlamEvaluation`, exactly as a live simulation would, so a
bag recorded with ``slamgym record`` scores what the run that recorded it scored.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from slamgym.evaluation.bench import DELTAS, BenchConfig, episode_result, write_outputs


def replay(
    bag: str | os.PathLike, frontends: tuple[str, ...], progress: bool = True, viewer=None
) -> dict:
    """Run ``frontends`` on ``bag``; a result dict as ``bench.run_scenario`` returns.
    ``viewer``: a :class:`~slamgym.evaluation.viewer.RerunLog` the replay is logged to."""
    import numpy as np
    from tqdm import tqdm

    from slamgym.envs.replay_env import BagReplayEnv
    from slamgym.evaluation.wrappers import SlamEvaluation, make_frontends

    base = BagReplayEnv(bag)
    fes = make_frontends(frontends)  # names, plug-ins included
    env = SlamEvaluation(base, fes, delta_m=DELTAS[0])
    log = (lambda obs, info: None) if viewer is None else viewer.log
    if viewer is not None:
        viewer.attach(env)
    seed = base.bag.metadata.get("seed")
    wall = time.perf_counter()
    try:
        obs, info = env.reset()
        log(obs, info)
        action = np.zeros(2, np.float32)
        done = False
        with tqdm(
            total=base.bag.n_scans,
            desc=base.scenario,
            unit="scan",
            disable=not progress,
            mininterval=2,
        ) as bar:
            while not done:
                obs, _, terminated, truncated, info = env.step(action)
                log(obs, info)
                done = terminated or truncated
                bar.update(1)
        result = episode_result(env, base.scenario, seed, fes, info, wall)
        result["laps_completed"] = base.bag.metadata.get("laps_completed")
        result["bag"] = str(bag)
        return result
    finally:
        env.close()


def write_replay_outputs(out: str | os.PathLike, result: dict, frontends: tuple[str, ...]) -> None:
    """results.json/.csv/.md, TUM files and plots, as ``slamgym bench`` writes them."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    laps = result.get("laps_completed") or 0.0
    config = BenchConfig(
        scenarios=(result["scenario"],),
        frontends=tuple(frontends),
        laps=float(laps),
        seed=int(result["seed"] or 0),
        workers=1,
        out=str(out),
    )
    write_outputs(out, config, [result], result["wall_seconds"])
