"""``slamgym replay``: front-ends on a recorded bag, scored and tabulated as ``slamgym bench``.

The bag streams through :class:`~slamgym.envs.replay_env.BagReplayEnv` into
:class:`~slamgym.evaluation.wrappers.SlamEvaluation`, exactly as a live simulation would, so a
bag recorded with ``slamgym record`` scores what the run that recorded it scored. A bag recorded
elsewhere is read with a :class:`~slamgym.rosbag.layout.BagLayout` (its topics, LiDAR model,
ground truth, extrinsics); front-ends that need what it lacks (encoders without an odometry
topic, an IMU) are skipped, and the result's ``skipped`` says which and why.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from slamgym.evaluation.bench import DELTAS, BenchConfig, episode_result, write_outputs

#: what each observation key is, for the skip messages
_INPUTS = {
    "wheels": "wheel encoders (/joint_states; or pass --odom-topic)",
    "imu": "an IMU (--imu-topic)",
    "lidar": "a LiDAR",
}


class NothingToRunError(ValueError):
    """Every front-end asked for needs what the recording does not have."""


def missing_inputs(frontend, observation_keys) -> list[str]:
    """The observation keys ``frontend`` declares it reads that the env does not give
    (``wheels`` is met by ``odom``)."""
    have = set(observation_keys)
    if "odom" in have:
        have.add("wheels")
    requires = getattr(frontend, "requires", None)  # a plug-in need not subclass Frontend
    return sorted(set(requires() if requires else ()) - have)


def skip_message(skipped: dict[str, list[str]]) -> str:
    """One line per skipped front-end: its name and what the recording lacks."""
    return "\n".join(
        f"skipped {name}: it needs {', '.join(_INPUTS.get(k, k) for k in keys)}, which the "
        "recording does not have"
        for name, keys in skipped.items()
    )


def replay(
    bag: str | os.PathLike,
    frontends: tuple[str, ...],
    progress: bool = True,
    layout=None,
    viewer=None,
) -> dict:
    """Run ``frontends`` on ``bag`` (read with ``layout``, a BagLayout, when given or when the
    bag is not slamgym's); a result dict as ``bench.run_scenario`` returns, plus ``bag`` and
    ``skipped`` (name -> the observation keys it lacked). Raises :class:`NothingToRunError` when
    every front-end is skipped. ``viewer``: a :class:`~slamgym.evaluation.viewer.RerunLog` the
    replay is logged to."""
    import numpy as np
    from tqdm import tqdm

    from slamgym.envs.replay_env import BagReplayEnv
    from slamgym.evaluation.wrappers import SlamEvaluation, make_frontends

    base = BagReplayEnv(bag, layout)
    try:
        fes = make_frontends(frontends)  # names, plug-ins included
        keys = base.observation_space.spaces
        skipped = {n: m for n, fe in fes.items() if (m := missing_inputs(fe, keys))}
        if len(skipped) == len(fes):
            raise NothingToRunError(skip_message(skipped) + "\nno front-end left to run")
        fes = {n: fe for n, fe in fes.items() if n not in skipped}
    except BaseException:
        base.close()
        raise
    env = SlamEvaluation(base, fes, delta_m=DELTAS[0])
    log = (lambda obs, info: None) if viewer is None else viewer.log
    if viewer is not None:
        viewer.attach(env)
    meta = getattr(base.bag, "metadata", {})
    seed = meta.get("seed")
    wall = time.perf_counter()
    try:
        obs, info = env.reset()
        log(obs, info)
        action = np.zeros(2, np.float32)
        done = False
        total = base.bag.n_scans if not base.foreign else base.bag.n_clouds
        with tqdm(
            total=total, desc=base.scenario, unit="scan", disable=not progress, mininterval=2
        ) as bar:
            while not done:
                obs, _, terminated, truncated, info = env.step(action)
                log(obs, info)
                done = terminated or truncated
                bar.update(1)
        result = episode_result(env, base.scenario, seed, fes, info, wall)
        result["laps_completed"] = meta.get("laps_completed")
        result["bag"] = str(bag)
        result["skipped"] = skipped
        if base.foreign:  # its clock is the bag's (often Unix time), not from 0
            gt, _ = env.trajectories()
            result["sim_seconds"] = float(gt.stamps[-1] - gt.stamps[0])
            result["clouds_outside_ground_truth"] = base.bag.skipped
            result["extrinsics_from"] = base.bag.extrinsics_source
        return result
    finally:
        env.close()


def write_replay_outputs(out: str | os.PathLike, result: dict, frontends: tuple[str, ...]) -> None:
    """results.json/.csv/.md, TUM files and plots, as ``slamgym bench`` writes them."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    laps = result.get("laps_completed") or 0.0
    ran = tuple(n for n in frontends if n not in result.get("skipped", {}))
    config = BenchConfig(
        scenarios=(result["scenario"],),
        frontends=ran,
        laps=float(laps),
        seed=int(result["seed"] or 0),
        workers=1,
        out=str(out),
    )
    write_outputs(out, config, [result], result["wall_seconds"])
