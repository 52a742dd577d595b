"""The RouteFollower at the ramp-30 attempt, on a kinematic robot (commands integrated exactly,
no physics): a robot that makes it drives on over the deck, skipping the detour; one that
stalls sideways on the slope backs off towards the approach waypoint and takes the detour."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from slamgym.agents import RouteFollower
from slamgym.envs.conditions import conditioned_spec
from slamgym.envs.scenarios import get_scenario
from slamgym.transforms import pose, quat_to_mat, yaw_quat

DT = 0.1


def _info(x, y, yaw, t):
    return {"ground_truth": {"pose": pose(quat_to_mat(yaw_quat(yaw)), [x, y, 0.0])}, "time": t}


def _drive(follower, x, y, yaw, steps, stuck_until=-1.0):
    """Integrate the follower's commands; the robot does not move before ``stuck_until`` s."""
    path, t = [], 0.0
    for _ in range(steps):
        v, w = follower.act(None, _info(x, y, yaw, t))
        if t >= stuck_until:
            x, y = x + v * DT * math.cos(yaw), y + v * DT * math.sin(yaw)
            yaw += w * DT
        t += DT
        path.append((x, y, follower.mode, follower.target))
    return path


def _follower(spec):
    return RouteFollower(SimpleNamespace(spec_data=spec, route=spec.route, drive_params=None))


def test_a_robot_that_makes_it_drives_on_over_the_deck():
    spec = conditioned_spec(get_scenario("Ramp30"), {"ramp_angle": 10.0})
    f = _follower(spec)
    path = _drive(f, *spec.route[0], 0.0, 600)
    assert f.attempt_log and f.attempt_log[0]["reached"] is True
    after = max(spec.detours) + 1
    on_to = next(i for i, p in enumerate(path) if p[3] == after)
    y = spec.extra["ramp_axis_start"][1]
    far = spec.extra["far_foot_x"]
    # from the deck along the axis, down the far slope: never off towards the detour (y = 0)
    leg = [p for p in path[on_to:] if p[0] < far + 2.0]
    assert leg and max(abs(p[1] - y) for p in leg) < 0.2
    assert any(p[3] > after for p in path)  # and on along the lap


def test_a_robot_stalled_sideways_backs_off_and_takes_the_detour():
    spec = get_scenario("Ramp30")
    f = _follower(spec)
    foot = spec.extra["foot_x"]
    x0, y0 = spec.route[1]
    # drive to the approach waypoint, then stand stuck on the slope turned 40 deg for 10 s
    path = _drive(f, x0 - 2.0, y0, 0.0, 20)
    assert f.mode == "climb"
    f_path = _drive(f, foot + 0.5, y0 + 0.3, math.radians(40.0), 300, stuck_until=10.0)
    modes = [p[2] for p in f_path]
    assert "retreat" in modes
    end = modes.index("follow", modes.index("retreat"))
    assert end * DT < 25.0  # backed off in a few seconds, not circling
    x, y, _, target = f_path[end]
    assert x < foot and np.hypot(x - x0, y - y0) < 1.5  # off the ramp, near the approach
    assert target == min(spec.detours) and f.attempt_log[0]["reached"] is False
    assert len(path) == 20
