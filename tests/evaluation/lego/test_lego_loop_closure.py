"""ICP loop closure: a revisit with a known drift is measured as the true relative pose."""

import importlib.util
from pathlib import Path

import numpy as np

from slamgym.evaluation.frontends.lego import loop_closure
from slamgym.evaluation.frontends.lego.keyframes import Keyframe, KeyframeGraph
from slamgym.evaluation.frontends.loam import optimization as opt

_spec = importlib.util.spec_from_file_location(
    "scene", Path(__file__).parent / "test_lego_scan_to_map.py"
)
scene = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(scene)


def _frame(rng, surfaces, corners, T, time):
    c, s = scene._scan(rng, surfaces, corners, T, n_s=3000)
    return Keyframe(c, s, np.zeros((0, 3)), time)


def test_revisit_with_known_drift_is_closed():
    rng = np.random.default_rng(0)
    surfaces, corners = scene._room(rng, 40000)
    g = KeyframeGraph()
    true0 = np.eye(4)
    g.consider(true0, _frame(rng, surfaces, corners, true0, 0.0))
    # far away, then back: the revisit's estimated pose has drifted by 0.3 m and 2 deg
    away = opt.to_matrix(np.array([6.0, 0.0, 0.0, 0.0, 0.0, 0.0]))
    g.consider(away, _frame(rng, surfaces, corners, away, 20.0))
    assert loop_closure.candidate(g, 20.0) is None  # too far and too recent
    true_back = opt.to_matrix(np.array([0.5, 0.3, 0.0, 0.0, 0.0, 0.1]))
    drift = opt.to_matrix(np.array([0.3, -0.2, 0.0, 0.0, 0.0, np.radians(2.0)]))
    g.consider(true_back @ drift, _frame(rng, surfaces, corners, true_back, 45.0))
    assert loop_closure.candidate(g, 45.0) == 0
    closure = loop_closure.close(g, 45.0)
    assert closure is not None and (closure.newest, closure.candidate) == (2, 0)
    truth = np.linalg.inv(true_back) @ true0
    err = np.linalg.inv(truth) @ closure.T
    assert np.linalg.norm(err[:3, 3]) < 0.05
    assert closure.fitness < loop_closure.MAX_FITNESS
