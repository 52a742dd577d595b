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
