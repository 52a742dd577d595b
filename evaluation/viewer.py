"""The 3D viewer: a run logged to Rerun (``--rerun`` on ``slamgym drive``, ``bench``, ``replay``).

A :class:`RerunLog` is handed the env (:meth:`RerunLog.attach`) and then every observation
(:meth:`RerunLog.log`, the reset's included); it logs, on the timeline ``sim_time``:

* ``world/robot``: the ground-truth pose (world<-base_link) as a transform, every step;
* ``world/scan``: every ``every``-th scan as points in the world frame, placed at the
  ground-truth pose of the scan's end, coloured by ``obs["lidar_intensity"]`` when the
  observation has it, else by height;
* ``world/trajectory/ground_truth`` and ``world/trajectory/<front-end>``: the trajectories as
  line strips growing step by step (the estimates odom<-base_link put in the world at the
  start pose); each strip is split into pieces of :data:`PIECE` points (entities ``.../0``,
  ``.../1``, ...) so a step logs at most that many points, not the whole path again;
* ``world/loop_closures/<front-end>``: for front-ends with ``loop_closures()`` (kiss-slam,
  slamgym-pgo, lego-loam), every closure accepted so far as a segment between the two
  ground-truth positions it links, green when right and red when false (judged as the bench
  judges them, :func:`~slamgym.evaluation.wrappers.judge_closures`), at every logged scan and
  at the end.

``rerun`` is imported here only, when a :class:`RerunLog` is made: a run without ``--rerun``
never loads it. With a file the recording is saved there (open it with ``rerun FILE.rrd``);
without one a viewer is spawned, or the one already running is connected to, which needs a
display.
"""

from __future__ import annotations

import os
import sys

import numpy as np

TIMELINE = "sim_time"
DEFAULT_EVERY = 10  # one scan in ten: one per simulated second at the LiDAR's 10 Hz
PIECE = 100  # points per trajectory strip entity
_PALETTE = (  # one colour per front-end, in order
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (188, 189, 34),
    (23, 190, 207),
)
_GROUND_TRUTH = (240, 240, 240)
_RIGHT, _FALSE = (40, 220, 40), (255, 30, 30)


class ViewerError(RuntimeError):
    """The viewer cannot be opened (the message says why and what to do instead)."""


def display_available() -> bool:
    """Whether a spawned viewer window could be shown here (Linux: X11 or Wayland)."""
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class RerunLog:
    """Logs one run to Rerun: saved to ``path`` (an ``.rrd`` file), or to a viewer spawned
    (or already running) here when ``path`` is None; every ``every``-th scan is logged."""

    def __init__(self, path: str | os.PathLike | None, every: int = DEFAULT_EVERY, name=None):
        if int(every) != every or every < 1:
            raise ValueError(f"every = {every!r}; expected a whole number of scans >= 1")
        if path is None and not display_available():
            raise ViewerError(
                "no display here ($DISPLAY and $WAYLAND_DISPLAY are unset) to spawn the Rerun "
                "viewer: pass a file, e.g. --rerun run.rrd, and open it with `rerun run.rrd` "
                "where there is one"
            )
        try:
            import rerun as rr
        except ImportError:
            raise ViewerError(
                "the 3D viewer needs rerun-sdk: pip install 'slamgym[viewer]'"
            ) from None
        self.rr, self.every = rr, int(every)
        self.rec = rr.RecordingStream("slamgym", recording_id=None)
        if name:
            self.rec.send_recording_name(str(name))
        if path is not None:
            self.rec.save(os.fspath(path))
        else:
            self.rec.spawn()
        self.rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self.rec.log("world/robot", rr.TransformAxes3D(0.5), static=True)
        self.rec.log("world/scan", rr.Points3D.from_fields(radii=[0.02]), static=True)
        body = rr.Boxes3D(  # a rough outline of the robot around base_link (the driven axle)
            centers=[0.1, 0.0, 0.25], half_sizes=[0.45, 0.38, 0.2], colors=[(200, 200, 200)]
        )
        self.rec.log("world/robot/body", body, static=True)
        self.env = None
        self.scans = 0  # scans logged so far
        self._count = 0
        self._stamps: list[float] = []
        self._gt: list[np.ndarray] = []
        self._strips: dict[str, list] = {}
        self._closures: dict[str, int] = {}
        self._world_odom: dict[str, np.ndarray] = {}

    # --- the hooks ------------------------------------------------------------------------
    def attach(self, env):
        """Read the LiDAR model, the extrinsics and (a SlamEvaluation) the front-ends' estimates
        off ``env`` from now on; returns ``env``, so it can be a ``wrap`` hook."""
        self.env = env
        return env

    def log(self, obs: dict, info: dict) -> None:
        """Log one observation (the reset's, then every step's) at ``info["time"]``."""
        if self.env is None:
            raise RuntimeError("RerunLog.log before attach(env): it needs the env's LiDAR model")
        rr, rec = self.rr, self.rec
        t = float(info["time"])
        T = np.asarray(info["ground_truth"]["pose"], dtype=float)
        rec.set_time(TIMELINE, duration=t)
        rec.log("world/robot", rr.Transform3D(translation=T[:3, 3], mat3x3=T[:3, :3]))
        self._stamps.append(t)
        self._gt.append(T.copy())
        self._grow("ground_truth", T, _GROUND_TRUTH)
        latest = getattr(self.env, "latest_estimates", None)
        if latest is not None:
            for i, (name, est) in enumerate(latest().items()):
                if name not in self._world_odom:  # odom is base_link at the start
                    self._world_odom[name] = T @ np.linalg.inv(est)
                self._grow(name, self._world_odom[name] @ est, _PALETTE[i % len(_PALETTE)])
        if self._count % self.every == 0:
            self._log_scan(obs, T)
            self._log_closures()
        self._count += 1

    def close(self) -> None:
        """Log the closures accepted since the last scan, and flush the recording."""
        if self._count:
            self._log_closures()
        self.rec.flush()
        self.rec.disconnect()

    def __enter__(self) -> RerunLog:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --- what is logged -------------------------------------------------------------------
    def _grow(self, name: str, T: np.ndarray, color: tuple) -> None:
        # the strip's current piece, logged whole: at most PIECE points a step
        strip = self._strips.setdefault(name, [0, []])  # [piece index, its points]
        new = not strip[1] or len(strip[1]) == PIECE
        if strip[1] and new:  # full: the next piece starts at this one's last point
            strip[0], strip[1] = strip[0] + 1, strip[1][-1:]
        strip[1].append(T[:3, 3].astype(np.float32))
        path = f"world/trajectory/{self._part(name)}/{strip[0]}"
        LineStrips3D = self.rr.LineStrips3D
        if new:  # its colour and width once: converting them is most of a log call's time
            self.rec.log(path, LineStrips3D.from_fields(colors=[color], radii=[0.03]), static=True)
        self.rec.log(path, LineStrips3D.from_fields(strips=[np.asarray(strip[1])]))

    def _log_scan(self, obs: dict, T: np.ndarray) -> None:
        u = self.env.unwrapped
        ranges = np.asarray(obs["lidar"])
        pts = np.asarray(u.lidar_points(ranges)[0], dtype=np.float64)
        T_wl = T @ np.asarray(u.extrinsics["lidar"], dtype=float)
        world = (pts @ T_wl[:3, :3].T + T_wl[:3, 3]).astype(np.float32)
        colors = self._scan_colors(obs, ranges, world)
        self.rec.log("world/scan", self.rr.Points3D.from_fields(positions=world, colors=colors))
        self.scans += 1

    @staticmethod
    def _scan_colors(obs: dict, ranges: np.ndarray, world: np.ndarray) -> np.ndarray:
        intensity = obs.get("lidar_intensity")
        if intensity is not None:
            values = np.asarray(intensity)[ranges > 0].astype(np.float32) / 100.0
            if len(values) != len(world):  # not one intensity per point: fall back to height
                values = None
        else:
            values = None
        if values is None:
            z = world[:, 2] if len(world) else np.zeros(0, np.float32)
            values = (z - z.min()) / max(float(np.ptp(z)), 1e-6) if len(z) else z
        return _turbo(np.clip(values, 0.0, 1.0))

    def _log_closures(self) -> None:
        from slamgym.evaluation.wrappers import judge_closures

        frontends = getattr(self.env, "frontends", None) or {}
        for name, frontend in frontends.items():
            method = getattr(frontend, "loop_closures", None)
            if method is None:
                continue
            closures = method()
            if len(closures) == self._closures.get(name, -1):
                continue
            self._closures[name] = len(closures)
            if not closures:
                continue
            stamps = np.asarray(self._stamps)
            try:
                false = judge_closures(stamps, self._gt, closures)
            except ValueError:  # a stamp not among the observations: show it unjudged
                false = None
            segments, colors = [], []
            for k, (t_i, t_j, _) in enumerate(closures):
                i, j = (int(np.argmin(np.abs(stamps - s))) for s in (t_i, t_j))
                segments.append(np.array([self._gt[i][:3, 3], self._gt[j][:3, 3]], np.float32))
                colors.append((255, 200, 0) if false is None else _FALSE if false[k] else _RIGHT)
            self.rec.log(
                f"world/loop_closures/{self._part(name)}",
                self.rr.LineStrips3D(segments, colors=colors, radii=[0.05]),
            )

    def _part(self, name: str) -> str:
        return self.rr.escape_entity_path_part(name)


def _turbo(values: np.ndarray) -> np.ndarray:
    """(N,) in [0, 1] -> (N, 3) uint8 colours of matplotlib's 'turbo' map."""
    global _TURBO
    if _TURBO is None:
        from matplotlib import colormaps

        _TURBO = (colormaps["turbo"](np.linspace(0.0, 1.0, 256))[:, :3] * 255).astype(np.uint8)
    return _TURBO[np.round(values * 255).astype(np.intp)]


_TURBO = None
