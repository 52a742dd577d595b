"""What a seed varies between two runs of a scenario, as a rerun of the real experiment would.

A rerun sets the robot down a little off its start mark, the operator drives a little faster or
slower and pushes the stick harder or softer, and the people are elsewhere on their walks and
walk at their own pace. :class:`Variation` holds the bands these are drawn from, every episode,
from the episode's seed; :class:`EpisodeDraws` holds one episode's values. (The robot unit's
calibration errors and the sensors' noise vary with the seed as well: they are the realism
model's, ``profile``, and come from the same seed whatever the variation.)

``Variation.seeded()`` is every env's default; ``Variation.none()`` is the fixed run: the route
start, the nominal driver and the scenario's walks, with nothing drawn, so its episodes are bit
for bit the ones from before variation existed.

Every band is uniform. Speeds and accelerations are drawn as scales of the nominal value, so a
scenario setting that changes the nominal (the people's speed, say) keeps the same spread
around it. The draws come from a child of the episode's seed sequence (``SeedSequence.spawn``),
not from the env's ``np_random`` stream, so they shift neither the unit's draws nor the sensor
noise: a seed's noise is the same with and without variation. Each group (start, driver,
people) has its own grandchild stream, so a draw added to one group leaves the others' values.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

import numpy as np

#: the scripted driver's nominal accelerations (m/s², rad/s²): a careful joystick operator's,
#: chosen with the driver (agents/route_follower.py); the seed gives no figure
NOMINAL_ACCEL = 1.0
NOMINAL_ANGULAR_ACCEL = 2.0

#: the widest start offsets a Variation accepts (m, m, deg): beyond them the start could leave
#: the route's first segment or its lane
START_LIMITS = {"start_along_m": 1.0, "start_across_m": 0.5, "start_yaw_deg": 10.0}
#: the range a scale band must stay within
SCALE_LIMITS = (0.5, 1.5)


@dataclass(frozen=True)
class Variation:
    """The bands a seed draws a run from; see the module docstring. ``name`` labels it."""

    name: str = "custom"
    #: the robot set down by hand at the start mark: uniform in [0, start_along_m] along the
    #: route's first segment, ±start_across_m to either side of it, ±start_yaw_deg turned
    start_along_m: float = 0.0
    start_across_m: float = 0.0
    start_yaw_deg: float = 0.0
    #: (low, high) scales of the scenario's cruise speed and of the driver's nominal linear and
    #: angular accelerations
    cruise_scale: tuple[float, float] = (1.0, 1.0)
    accel_scale: tuple[float, float] = (1.0, 1.0)
    angular_accel_scale: tuple[float, float] = (1.0, 1.0)
    #: (low, high) scale of each walker's speed, and whether each starts anywhere on its loop
    walking_speed_scale: tuple[float, float] = (1.0, 1.0)
    walking_phase: bool = False

    def __post_init__(self) -> None:
        for name, limit in START_LIMITS.items():
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value)):
                raise ValueError(f"Variation.{name} = {value!r}; expected a number in [0, {limit}]")
            if not 0.0 <= value <= limit:
                raise ValueError(f"Variation.{name} = {value!r}; expected a number in [0, {limit}]")
        lo_limit, hi_limit = SCALE_LIMITS
        for name in ("cruise_scale", "accel_scale", "angular_accel_scale", "walking_speed_scale"):
            band = getattr(self, name)
            try:
                lo, hi = (float(v) for v in band)
            except (TypeError, ValueError):
                lo = hi = math.nan
            if not lo_limit <= lo <= hi <= hi_limit:
                raise ValueError(
                    f"Variation.{name} = {band!r}; expected (low, high) scales with "
                    f"{lo_limit} <= low <= high <= {hi_limit}"
                )
        if not isinstance(self.walking_phase, bool):
            raise ValueError(f"Variation.walking_phase = {self.walking_phase!r}; expected a bool")

    @classmethod
    def none(cls) -> Variation:
        """The fixed run: nothing drawn."""
        return cls(name="none")

    @classmethod
    def seeded(cls) -> Variation:
        """The bands of a rerun, each with its source (docs/design.md, Variation)."""
        return cls(
            name="seeded",
            # estimates: a robot set down by hand at a floor mark; no measured figure was found
            start_along_m=0.3,
            start_across_m=0.2,
            start_yaw_deg=3.0,
            # the seed's six drives (Table 3.2 distance / duration) have mean speeds of
            # 0.727-0.757 m/s, -2.5 ... +1.6 % about their mean 0.745 m/s
            cruise_scale=(0.975, 1.025),
            # estimates: no measured spread of an operator's joystick accelerations was found
            accel_scale=(0.8, 1.2),
            angular_accel_scale=(0.8, 1.2),
            # Bohannon 1997 (Age and Ageing 26:15): mean comfortable gait speeds of adults by
            # sex and decade span 127.2-146.2 cm/s, ±7 % about their middle; the scale keeps
            # the seed's 0.8 m/s as the centre
            walking_speed_scale=(0.93, 1.07),
            walking_phase=True,  # people are wherever they are when a run starts
        )

    @property
    def is_none(self) -> bool:
        """Nothing varies: no draw is made at all."""
        none = Variation.none()
        return all(getattr(self, f.name) == getattr(none, f.name) for f in fields(self)[1:])

    def as_dict(self) -> dict:
        return asdict(self)


def variation_profile(variation: str | Variation) -> Variation:
    """``"seeded"`` / ``"none"`` or a :class:`Variation`."""
    if isinstance(variation, Variation):
        return variation
    if variation == "seeded":
        return Variation.seeded()
    if variation == "none":
        return Variation.none()
    raise ValueError(f"variation = {variation!r}; expected 'seeded', 'none' or a Variation")


@dataclass(frozen=True)
class DriveParams:
    """The scripted driver's speeds for one episode (``env.unwrapped.drive_params``; the
    :class:`~slamgym.agents.RouteFollower` reads them)."""

    cruise_speed: float  # m/s on straights
    max_accel: float  # m/s²
    max_angular_accel: float  # rad/s²

    @classmethod
    def nominal(cls, cruise_speed: float) -> DriveParams:
        return cls(float(cruise_speed), NOMINAL_ACCEL, NOMINAL_ANGULAR_ACCEL)

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class EpisodeDraws:
    """One episode's run (``env.unwrapped.episode_draws``; plain values, JSON-able)."""

    start_offset: tuple[float, float, float]  # along m, across m (left +), yaw rad (left +)
    drive: DriveParams
    walker_phase_m: tuple[float, ...]  # where each person is on its loop at t = 0
    walker_speed: tuple[float, ...]  # m/s

    def as_dict(self) -> dict:
        return asdict(self)


def draw_episode(
    variation: Variation,
    cruise_speed: float,
    walks: tuple[tuple[float, float, float], ...],
    np_random: np.random.Generator,
) -> EpisodeDraws:
    """One episode's run: ``cruise_speed`` (m/s) is the scenario's, ``walks`` holds every
    walker's nominal (phase m, speed m/s, loop length m). Nothing is drawn when
    ``variation.is_none``; otherwise the draws come from a child of ``np_random``'s seed
    sequence (its stream is left as it is)."""
    nominal = DriveParams.nominal(cruise_speed)
    phases = tuple(float(p) for p, _, _ in walks)
    speeds = tuple(float(s) for _, s, _ in walks)
    if variation.is_none:
        return EpisodeDraws((0.0, 0.0, 0.0), nominal, phases, speeds)
    start_rng, drive_rng, walk_rng = (
        np.random.default_rng(s) for s in _child_sequence(np_random).spawn(3)
    )
    v = variation
    offset = (
        float(start_rng.uniform(0.0, v.start_along_m)),
        float(start_rng.uniform(-v.start_across_m, v.start_across_m)),
        math.radians(float(start_rng.uniform(-v.start_yaw_deg, v.start_yaw_deg))),
    )
    drive = DriveParams(
        nominal.cruise_speed * float(drive_rng.uniform(*v.cruise_scale)),
        nominal.max_accel * float(drive_rng.uniform(*v.accel_scale)),
        nominal.max_angular_accel * float(drive_rng.uniform(*v.angular_accel_scale)),
    )
    n = len(walks)
    scale = walk_rng.uniform(*v.walking_speed_scale, size=n)
    where = walk_rng.uniform(0.0, 1.0, size=n)  # drawn either way: the speeds stay put
    if v.walking_phase:
        phases = tuple(float(f * length) for f, (_, _, length) in zip(where, walks))
    speeds = tuple(float(s * k) for s, k in zip(speeds, scale))
    return EpisodeDraws(offset, drive, phases, speeds)


def start_pose(route, offset: tuple[float, float, float]) -> tuple[float, float, float]:
    """(x m, y m, yaw rad): ``offset`` = (along, across, yaw) from ``route[0]`` facing
    ``route[1]``, along the first segment and to its left."""
    start = np.asarray(route[0], dtype=float)
    ahead = np.asarray(route[1], dtype=float) - start
    yaw = math.atan2(ahead[1], ahead[0])
    along, across, turn = offset
    if along == across == turn == 0.0:
        return float(start[0]), float(start[1]), yaw
    u = ahead / np.linalg.norm(ahead)
    xy = start + along * u + across * np.array([-u[1], u[0]])
    return float(xy[0]), float(xy[1]), yaw + turn


def _child_sequence(np_random: np.random.Generator) -> np.random.SeedSequence:
    """The next child of the generator's seed sequence (``reset(seed=s)`` starts a new one, so
    its first episode always gets child 0); a generator without one gives an integer instead."""
    seq = getattr(np_random.bit_generator, "seed_seq", None)
    if isinstance(seq, np.random.SeedSequence):
        return seq.spawn(1)[0]
    return np.random.SeedSequence(int(np_random.integers(2**63)))
