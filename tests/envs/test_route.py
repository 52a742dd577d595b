import numpy as np
import pytest

from slamgym.envs.route import RouteTracker

SQUARE = ((0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0))


def drive_along(tracker, pts, step=0.1):
    for a, b in zip(pts[:-1], pts[1:]):
        a, b = np.asarray(a), np.asarray(b)
        n = max(1, int(np.linalg.norm(b - a) / step))
        for t in np.linspace(0, 1, n + 1):
            tracker.update(a + t * (b - a))


def test_two_laps_of_a_square_are_counted():
    tr = RouteTracker(SQUARE, (), laps=2)
    drive_along(tr, list(SQUARE) + [SQUARE[0]])
    assert tr.laps_completed == pytest.approx(1.0)
    assert not tr.done
    drive_along(tr, list(SQUARE) + [SQUARE[0]])
    assert tr.done
    assert tr.lap_length == pytest.approx(40.0)


def test_fraction_of_a_lap_and_progress():
    tr = RouteTracker(SQUARE, (), laps=0.5)
    drive_along(tr, [SQUARE[0], SQUARE[1], (10.0, 5.0)])
    assert tr.progress_m(np.array([10.0, 5.0])) == pytest.approx(15.0)
    assert not tr.done
    drive_along(tr, [(10.0, 5.0), SQUARE[2]])
    assert tr.done


def test_attempt_waypoints_are_not_gates():
    route = ((0.0, 0.0), (10.0, 0.0), (20.0, 0.0), (10.0, 10.0))
    tr = RouteTracker(route, attempts=(2,), laps=1)
    assert tr.n_gates == 3
    drive_along(tr, [(0, 0), (10, 0), (10, 10), (0, 0)])
    assert tr.done


def test_bad_laps_rejected():
    with pytest.raises(ValueError, match="laps"):
        RouteTracker(SQUARE, (), laps=0)


def test_detour_gates_are_skipped_by_a_robot_that_made_it():
    # 0 -> 1 (approach) -> 2 attempt -> 3, 4 detour -> 5 after the detour -> 6
    route = (
        (0.0, 0.0),
        (10.0, 0.0),
        (14.0, 0.0),
        (12.0, 5.0),
        (20.0, 5.0),
        (22.0, 0.0),
        (30.0, -8.0),
    )
    made_it = RouteTracker(route, attempts=(2,), laps=1, detours=(3, 4))
    drive_along(made_it, [(0, 0), (10, 0), (22, 0)])  # straight over, never near the detour
    assert made_it.passed == 4  # approach, both detour gates and the one after them
    failed = RouteTracker(route, attempts=(2,), laps=1, detours=(3, 4))
    drive_along(failed, [(0, 0), (10, 0), (12, 5)])
    assert failed.passed == 2  # the detour's first gate, as any gate
    drive_along(failed, [(12, 5), (20, 5), (22, 0)])
    assert failed.passed == 4
