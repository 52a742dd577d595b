"""SlamEvaluation: one simulation feeds every attached SLAM front-end and scores it at episode end.

Example::

    import gymnasium as gym, slamgym
    from slamgym.evaluation import SlamEvaluation
    from slamgym.evaluation.frontends import make_frontend
    env = SlamEvaluation(gym.make("slamgym/Static-v0", laps=0.2),
                         frontends={"wheel": make_frontend("wheel")}, delta_m=10.0)
    # ... run an episode; at its end: info["slam"]["wheel"]["ate_m"], ["rte_pct"], ...
    env = SlamEvaluation(env, ["wheel", "examples.my_frontend:make"])  # or by name

A name is what :func:`~slamgym.evaluation.frontends.make_frontend` takes: a registered name, an
entry point of ``slamgym.frontends`` or ``package.module:factory``.

Front-ends see ``obs`` and the sim time only, never ``info``: ground truth stays with the
wrapper, which records it beside each estimate and hands both to
:func:`slamgym.evaluation.metrics.evaluate` when the episode terminates or is truncated.

A front-end whose ``update`` raises has failed: it is logged with its traceback, not called
again, and scored as failed (no figures, ``error`` says when and why); its trajectory up to the
failure is kept. The other front-ends and the simulation go on, so one system's crash does not
cost a long run of the others.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Iterable, Mapping

import gymnasium as gym
import numpy as np

from slamgym.evaluation.metrics import evaluate
from slamgym.frontend import FrontendSpec
from slamgym.trajectory import Trajectory

log = logging.getLogger(__name__)

RESULT_FIELDS = ("ate_m", "rte_pct", "rre_deg_per_m", "coverage", "distance_m", "n_poses")
# a loop closure is false if its relative pose is off the ground truth's by more than this
FALSE_CLOSURE_M = 0.5
FALSE_CLOSURE_DEG = 5.0
FAILED = "front-end failed"  # how a failed front-end's ``error`` begins


def judge_closures(stamps, gt_poses, closures) -> list[bool]:
    """For each closure ``(stamp_i, stamp_j, T_i_j)`` (base_link_i<-base_link_j) whether it is
    false: its error against the true base_link_i<-base_link_j exceeds 0.5 m or 5 deg."""
    stamps = np.asarray(stamps, dtype=float)
    verdicts = []
    for t_i, t_j, T_ij in closures:
        i, j = (int(np.argmin(np.abs(stamps - t))) for t in (t_i, t_j))
        for t, k in ((t_i, i), (t_j, j)):
            if abs(stamps[k] - t) > 1e-6:
                raise ValueError(f"closure stamp {t!r} s is not an observation's time")
        true = np.linalg.inv(gt_poses[i]) @ gt_poses[j]
        err = np.linalg.inv(true) @ np.asarray(T_ij, dtype=float)
        angle = np.degrees(np.arccos(np.clip((np.trace(err[:3, :3]) - 1) / 2, -1.0, 1.0)))
        verdicts.append(
            bool(np.linalg.norm(err[:3, 3]) > FALSE_CLOSURE_M or angle > FALSE_CLOSURE_DEG)
        )
    return verdicts


def make_frontends(frontends: Mapping | Iterable[str] | str) -> dict:
    """``{name: Frontend}`` from ``{name: Frontend or name}``, names, or one name; names are
    made here (by the registry, an entry point or ``package.module:factory``)."""
    from slamgym.evaluation.frontends import make_frontend

    if isinstance(frontends, str):
        frontends = [frontends]
    if not isinstance(frontends, Mapping):
        names = list(frontends)
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"front-end(s) {', '.join(map(repr, twice))} named twice")
        frontends = {n: n for n in names}
    return {n: make_frontend(fe) if isinstance(fe, str) else fe for n, fe in frontends.items()}


class SlamEvaluation(gym.Wrapper):
    """Attach front-ends ``{name: frontend}`` (or names, see :func:`make_frontends`); at episode
    end ``info["slam"][name]`` holds
    ``ate_m, rte_pct, rre_deg_per_m, coverage, distance_m, n_poses`` (Δ = ``delta_m``) and
    ``seconds_per_scan`` (the front-end's mean update time); for front-ends with a
    ``loop_closures()`` method, ``loop_closures`` (accepted) and ``false_closures`` (judged
    against ground truth by :func:`judge_closures`), else None. A front-end that raised has
    NaN figures and ``error`` = "front-end failed at t = ... s: ..." (see the module's notes)."""

    def __init__(
        self, env: gym.Env, frontends: Mapping | Iterable[str] | str, delta_m: float = 10.0
    ) -> None:
        super().__init__(env)
        if not (np.isfinite(delta_m) and delta_m > 0):
            raise ValueError(f"delta_m = {delta_m!r}; expected a positive distance in metres")
        self.frontends = make_frontends(frontends)
        if not self.frontends:
            raise ValueError("SlamEvaluation needs at least one front-end, got none")
        self.delta_m = float(delta_m)
        self._stamps: list[float] = []
        self._gt: list[np.ndarray] = []
        self._est: dict[str, list[np.ndarray]] = {}
        self._seconds: dict[str, float] = {}
        self._failed: dict[str, str] = {}  # name -> why, for front-ends whose update raised
        self.results: dict[str, dict] = {}

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        spec = FrontendSpec.from_env(self.env.unwrapped)
        for frontend in self.frontends.values():
            frontend.reset(spec)
        self._stamps, self._gt = [], []
        self._est = {name: [] for name in self.frontends}
        self._seconds = dict.fromkeys(self.frontends, 0.0)
        self._failed = {}
        self.results = {}
        self._record(obs, info)
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._record(obs, info)
        if terminated or truncated:
            self.results = self.score(self.delta_m)
            info["slam"] = self.results
        return obs, reward, terminated, truncated, info

    def _record(self, obs, info) -> None:
        t = float(info["time"])
        self._stamps.append(t)
        self._gt.append(np.asarray(info["ground_truth"]["pose"], dtype=float).copy())
        for name, frontend in self.frontends.items():
            if name in self._failed:
                continue
            start = time.perf_counter()
            try:
                estimate = np.asarray(frontend.update(obs, t), dtype=float)
                if estimate.shape != (4, 4) or not np.all(np.isfinite(estimate)):
                    what = "non-finite" if estimate.shape == (4, 4) else f"shape {estimate.shape}"
                    raise ValueError(f"update() returned a {what} pose; expected a finite 4x4")
            except Exception as exc:  # a failed system is a result; Ctrl-C still stops the run
                self._failed[name] = f"{FAILED} at t = {t:.2f} s: {type(exc).__name__}: {exc}"
                log.error("%s; it is scored as failed, the others go on", self._failed[name],
                          exc_info=True)  # fmt: skip
                continue
            finally:
                self._seconds[name] += time.perf_counter() - start
            self._est[name].append(estimate.copy())

    def trajectories(self) -> tuple[Trajectory, dict[str, Trajectory]]:
        """Ground truth (world<-base_link) and every estimate (odom<-base_link) so far; a
        failed front-end's up to its failure (none if it failed on its first update)."""
        stamps = np.asarray(self._stamps)
        gt = Trajectory(stamps, np.asarray(self._gt))
        return gt, {
            name: Trajectory(stamps[: len(p)], np.asarray(p)) for name, p in self._est.items() if p
        }

    @property
    def failures(self) -> dict[str, str]:
        """``{name: why}`` of the front-ends whose update raised in this episode."""
        return dict(self._failed)

    def latest_estimates(self) -> dict[str, np.ndarray]:
        """Every front-end's estimate (odom<-base_link) of the latest observation (the viewer's
        per-step view; :meth:`trajectories` copies them all)."""
        return {name: poses[-1] for name, poses in self._est.items() if poses}

    def seconds_per_scan(self, name: str) -> float:
        calls = len(self._est[name]) + (name in self._failed)
        return self._seconds[name] / max(1, calls)

    def score(self, delta_m: float) -> dict[str, dict]:
        """Metrics of every front-end against the ground truth at Δ = ``delta_m``."""
        gt, estimates = self.trajectories()
        out = {}
        for name in self.frontends:
            if name in self._failed:
                record = dict.fromkeys(RESULT_FIELDS, float("nan"))
                record["error"] = self._failed[name]
            else:
                try:
                    result = evaluate(gt, estimates[name], delta_m=delta_m)
                except ValueError as exc:  # too short for delta_m, too little coverage, ...
                    record = dict.fromkeys(RESULT_FIELDS, float("nan"))
                    record["error"] = f"{type(exc).__name__}: {exc}"
                else:
                    record = {field: getattr(result, field) for field in RESULT_FIELDS}
            record["seconds_per_scan"] = self.seconds_per_scan(name)
            closures = getattr(self.frontends[name], "loop_closures", None)
            record["loop_closures"] = record["false_closures"] = None  # no loop closure
            if closures is not None and name not in self._failed:  # judged after the run
                false = judge_closures(gt.stamps, gt.poses, closures())
                record["loop_closures"], record["false_closures"] = len(false), sum(false)
            out[name] = record
        return out
