"""Keyframes every 0.3 m into iSAM2; a loop closure moves the graph."""

import numpy as np
import pytest

from slamgym.evaluation.frontends.lego.keyframes import Keyframe, KeyframeError, KeyframeGraph, due
from slamgym.evaluation.frontends.loam import optimization as opt

EMPTY = Keyframe(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3)), 0.0)


def _at(x, y=0.0, yaw=0.0):
    return opt.to_matrix(np.array([x, y, 0.0, 0.0, 0.0, yaw]))


def test_due_at_the_distance():
    assert due(None, np.zeros(3), 0.3)
    assert not due(np.zeros(3), np.array([0.29, 0.0, 0.0]), 0.3)
    assert due(np.zeros(3), np.array([0.2, 0.0, 0.23]), 0.3)  # 3-D distance


def test_keyframes_every_0_3_m_with_the_mapped_poses():
    g = KeyframeGraph()
    added = [g.consider(_at(0.125 * k), EMPTY) for k in range(13)]  # 0 .. 1.5 m
    assert added == [k % 3 == 0 for k in range(13)]  # 0.25 m is not enough, 0.375 m is
    np.testing.assert_allclose(g.positions[:, 0], [0.0, 0.375, 0.75, 1.125, 1.5], atol=1e-9)


def test_loop_closure_pulls_the_end_back():
    g = KeyframeGraph()
    for k in range(10):
        g.consider(_at(0.5 * k), EMPTY)
    # the last keyframe really is where the first one is (a loop), but the chain says 4.5 m
    g.add_loop(9, 0, np.eye(4), variance=0.01)
    assert np.linalg.norm(g.positions[-1]) < np.linalg.norm([4.5, 0, 0])
    assert g.positions[0] == pytest.approx(np.zeros(3), abs=1e-3)


def _corridor_laps(n=300, step=0.301, seg=100, turn_deg=1.0):
    """Keyframe poses 0.301 m apart: 30 m straight, a 100 deg arc, 30 m straight, ..."""
    T, out = np.eye(4), [np.eye(4)]
    for k in range(n):
        yaw = np.radians(turn_deg) if (k // seg) % 2 else 0.0
        T = T @ opt.to_matrix(np.array([step, 0.0, 0.0, 0.0, 0.0, yaw]))
        out.append(T)
    return out


def test_a_long_chain_of_tight_factors_stays_solvable():
    """With LeGO-LOAM's sigmas (1e-4 m), GTSAM's Cholesky called this chain indeterminate at
    keyframe 262 (RuntimeError; 214 on SymmetricCorridor); QR solves it: every pose is kept."""
    g = KeyframeGraph()
    truth = _corridor_laps()
    for T in truth:
        assert g.consider(T, EMPTY)
    assert len(g) == len(truth)
    np.testing.assert_allclose(g.poses, np.array(truth), atol=1e-6)


def test_a_non_finite_pose_never_reaches_the_graph():
    g = KeyframeGraph()
    g.consider(_at(0.0), EMPTY)
    bad = _at(0.5)
    bad[0, 3] = np.nan
    with pytest.raises(KeyframeError, match="mapped pose is not finite"):
        g.consider(bad, EMPTY)
    assert len(g) == 1 and len(g.graph.poses()) == 1
