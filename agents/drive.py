"""Run one scripted-teleop episode and summarise what the robot did (``slamgym drive``)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from slamgym import constants as C
from slamgym.agents.episode import run_route_episode
from slamgym.envs.scenarios import get_scenario
from slamgym.transforms import rpy_from_mat

MOVING_SPEED = 0.05  # m/s; below this a wheel's slip ratio is not counted


@dataclass
class DriveReport:
    scenario: str
    laps_requested: float
    laps_completed: float
    steps: int
    duration_s: float
    distance_m: float  # ground-truth path length (3D)
    encoder_distance_m: float  # what the wheels say: mean of both wheels' |r dtheta|
    max_pitch_deg: float
    max_height_m: float  # above the start height
    mean_abs_slip: float  # over steps where the robot or its wheels move
    slip_fraction: float  # share of those steps with |slip| > 0.2 on a driven wheel
    terminated: bool
    truncated: bool
    wall_time_s: float
    real_time_factor: float
    table_duration_s: float
    table_distance_m: float
    attempts: list = field(default_factory=list)  # ramp-30 attempts on the slope: encoder vs true
    zone_slip: dict | None = None  # slippery zone: slip on the zone against the floor outside
    draws: dict | None = None  # the run the seed drew: start offset, driver, walks (variation)

    def as_dict(self) -> dict:
        return asdict(self)

    def lines(self) -> list[str]:
        scale = self.laps_requested / 2.0
        rows = [
            f"scenario            {self.scenario}",
            f"laps                {self.laps_completed:.2f} of {self.laps_requested:g}",
            f"duration            {self.duration_s:8.1f} s   (Table 3.2 scaled: "
            f"{self.table_duration_s * scale:.1f} s)",
            f"distance            {self.distance_m:8.1f} m   (Table 3.2 scaled: "
            f"{self.table_distance_m * scale:.1f} m)",
            f"encoder distance    {self.encoder_distance_m:8.1f} m",
            f"max pitch           {self.max_pitch_deg:8.2f} deg",
            f"max height          {self.max_height_m:8.3f} m",
            f"wheel slip          mean |s| {self.mean_abs_slip:.3f}, "
            f"|s|>0.2 in {100 * self.slip_fraction:.1f} % of moving steps",
            f"real-time factor    {self.real_time_factor:8.1f} x  ({self.wall_time_s:.1f} s wall)",
        ]
        if self.draws:  # what the seed drew (slamgym.envs.variation)
            (along, across, yaw), d = self.draws["start_offset"], self.draws["drive"]
            rows += [
                f"start offset        {along:+.3f} m along, {across:+.3f} m across, "
                f"{math.degrees(yaw):+.2f} deg",
                f"driver              {d['cruise_speed']:.3f} m/s, {d['max_accel']:.2f} m/s², "
                f"{d['max_angular_accel']:.2f} rad/s²",
            ]
        if self.zone_slip:
            z = self.zone_slip
            rows.append(
                f"slip on the zone    mean |s| {z['inside_mean']:.3f}, |s|>0.1 in "
                f"{100 * z['inside_fraction']:.1f} % of moving steps ({z['inside_steps']} steps)"
            )
            rows.append(
                f"slip off the zone   mean |s| {z['outside_mean']:.3f}, |s|>0.1 in "
                f"{100 * z['outside_fraction']:.1f} % of moving steps"
            )
        for i, a in enumerate(self.attempts):
            rows.append(
                f"ramp attempt {i}      {a['duration_s']:.1f} s on the slope, encoders "
                f"{a['encoder_m']:.2f} m vs "
                f"true {a['true_m']:.2f} m, reached deck: {a['reached']}"
            )
        return rows


class _Tally:
    """What ``slamgym drive`` reports, gathered step by step from ``obs`` and ``info``."""

    def __init__(self) -> None:
        self.dist = self.enc = 0.0
        self.max_pitch = self.max_h = 0.0
        self.slips, self.slip_xy, self.moving = [], [], 0

    def reset(self, obs: dict, info: dict) -> None:
        self.z0 = info["ground_truth"]["pose"][2, 3]
        self.prev = info["ground_truth"]["pose"][:3, 3].copy()
        self.prev_wheels = obs["wheels"].copy()
        self.positions, self.enc_cum, self.times = [self.prev.copy()], [0.0], [0.0]

    def step(self, obs: dict, info: dict) -> None:
        T = info["ground_truth"]["pose"]
        p = T[:3, 3]
        self.dist += float(np.linalg.norm(p - self.prev))
        self.prev = p.copy()
        self.enc += float(np.mean(np.abs(obs["wheels"] - self.prev_wheels))) * C.WHEEL_RADIUS
        self.prev_wheels = obs["wheels"].copy()
        self.positions.append(p.copy())
        self.enc_cum.append(self.enc)
        self.times.append(info["time"])
        self.max_pitch = max(self.max_pitch, abs(math.degrees(rpy_from_mat(T[:3, :3])[1])))
        self.max_h = max(self.max_h, float(p[2] - self.z0))
        diag = info["diagnostics"]
        travel = np.maximum(np.abs(diag["wheel_travel_m"]), np.abs(diag["ground_travel_m"]))
        if (travel > MOVING_SPEED * C.LIDAR_PERIOD).any():
            self.moving += 1
            self.slips.append(float(np.max(np.abs(diag["wheel_slip"]))))
            self.slip_xy.append(p[:2].copy())


def drive(
    scenario: str,
    laps: float = 2.0,
    seed: int = 0,
    progress: bool = False,
    env_kwargs: dict | None = None,
    on_step=None,
    on_reset=None,
    wrap=None,
) -> DriveReport:
    """Drive ``laps`` laps of ``scenario`` with the RouteFollower.

    ``on_reset(obs, info)`` / ``on_step(obs, info)``, when given, see the reset's and every
    step's observation; ``wrap(env)``, when given, is handed the env before the reset and
    returns the env to drive (the viewer's ``attach`` returns it as it is).
    """
    spec = get_scenario(scenario)
    tally = _Tally()

    def reset(obs, info):
        tally.reset(obs, info)
        if on_reset is not None:
            on_reset(obs, info)

    def step(obs, info):
        tally.step(obs, info)
        if on_step is not None:
            on_step(obs, info)

    ep = run_route_episode(
        spec.name,
        laps,
        seed,
        env_kwargs=env_kwargs,
        wrap=wrap,
        on_reset=reset,
        on_step=step,
        progress=progress,
        desc=spec.name,
    )
    info = ep.info
    slips_a = np.asarray(tally.slips) if tally.slips else np.zeros(1)
    attempts = _attempts(
        ep.follower.attempt_log, np.asarray(tally.times), np.asarray(tally.positions), tally.enc_cum
    )
    return DriveReport(
        scenario=spec.name,
        laps_requested=laps,
        laps_completed=ep.laps_completed,
        steps=ep.steps,
        duration_s=float(info["time"]),
        distance_m=tally.dist,
        encoder_distance_m=tally.enc,
        max_pitch_deg=tally.max_pitch,
        max_height_m=tally.max_h,
        mean_abs_slip=float(np.mean(slips_a)),
        slip_fraction=float(np.mean(slips_a > 0.2)) if tally.moving else 0.0,
        terminated=ep.terminated,
        truncated=ep.truncated,
        wall_time_s=ep.wall_seconds,
        real_time_factor=ep.real_time_factor,
        table_duration_s=spec.table_duration_s,
        table_distance_m=spec.table_distance_m,
        attempts=attempts,
        zone_slip=_zone_slip(spec.extra, np.asarray(tally.slips), np.asarray(tally.slip_xy)),
        draws=ep.env.unwrapped.episode_draws.as_dict(),
    )


def _zone_slip(extra: dict, slips: np.ndarray, xy: np.ndarray) -> dict | None:
    """Slip statistics on the slippery zone (1 m inside its edges) and off it."""
    if "zone_min" not in extra or len(slips) == 0:
        return None
    lo, hi = np.asarray(extra["zone_min"]) + 1.0, np.asarray(extra["zone_max"]) - 1.0
    inside = np.all((xy > lo) & (xy < hi), axis=1)

    def stats(s):
        return (float(np.mean(s)), float(np.mean(s > 0.1))) if len(s) else (0.0, 0.0)

    (im, i_f), (om, o_f) = stats(slips[inside]), stats(slips[~inside])
    return {
        "inside_mean": im,
        "inside_fraction": i_f,
        "inside_steps": int(inside.sum()),
        "outside_mean": om,
        "outside_fraction": o_f,
    }


def _attempts(log, times, positions, enc_cum) -> list[dict]:
    """Encoder distance against true distance over each ramp attempt's climbing phase."""
    out = []
    enc_cum = np.asarray(enc_cum)
    for a in log:
        if "end_time" not in a:
            continue
        i0 = int(np.searchsorted(times, a["start_time"]))
        i1 = int(np.searchsorted(times, a["end_time"]))
        # count from the moment the robot leaves the floor (wheels on the slope)
        lifted = np.flatnonzero(positions[i0 : i1 + 1, 2] - positions[0, 2] > 0.02)
        if lifted.size:
            i0 = i0 + int(lifted[0])
        steps = np.linalg.norm(np.diff(positions[i0 : i1 + 1], axis=0), axis=1)
        out.append(
            {
                "start_time": a["start_time"],
                "duration_s": float(a["end_time"] - times[i0]),
                "encoder_m": float(enc_cum[i1] - enc_cum[i0]),
                "true_m": float(steps.sum()),
                "max_height_m": float(positions[i0 : i1 + 1, 2].max() - positions[0, 2]),
                "reached": bool(a["reached"]),
            }
        )
    return out
