"""The data a scenario is made of: which scene file, which route, which moving people.

A scenario is data, not code: the hall and its perturbation live in ``assets/`` as MJCF, the
route and pedestrian loops here as waypoints in the world frame (metres, x east, y north).
"""

from __future__ import annotations

from dataclasses import dataclass, field

Point = tuple[float, float]


@dataclass(frozen=True)
class PedestrianLoop:
    """A person walking a closed polyline at constant speed (mocap body ``pedestrian_<i>``)."""

    waypoints: tuple[Point, ...]
    speed: float = 0.8  # m/s, the seed's walking speed
    phase_m: float = 0.0  # where along the loop the walk starts at t = 0


@dataclass(frozen=True)
class ScenarioSpec:
    """One registered scenario.

    ``route`` is one lap as a closed polyline: the robot starts on ``route[0]`` facing
    ``route[1]`` and a lap ends back at ``route[0]``. Indices in ``attempts`` mark waypoints the
    driver tries to reach but may not (the 30 deg ramp deck): the driver heads for it, and once
    it stops making progress it reverses to the previous waypoint and carries on to the next.
    Attempt waypoints are not lap gates. Indices in ``detours`` (after an attempt) are driven
    only when the attempt fails: a driver that makes it drives from the attempt waypoint
    straight to the waypoint after them, and the lap's bookkeeping lets it skip their gates.
    """

    name: str  # command-line name and id stem: "Static" -> slamgym/Static-v0
    scene: str  # scene file in assets/
    description: str
    route: tuple[Point, ...]
    table_duration_s: float  # seed Table 3.2, two laps
    table_distance_m: float  # seed Table 3.2, two laps
    pedestrians: tuple[PedestrianLoop, ...] = ()
    attempts: tuple[int, ...] = ()
    detours: tuple[int, ...] = ()
    cruise_speed: float = 0.8  # m/s, the route follower's speed on straights
    extra: dict = field(
        default_factory=dict
    )  # free-form facts tests may check (zone bounds, ramp pose)

    @property
    def env_id(self) -> str:
        return f"slamgym/{self.name}-v0"
