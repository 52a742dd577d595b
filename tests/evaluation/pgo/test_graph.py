"""The GTSAM pose graph: a known chain is recovered, a loop removes drift, a wrong loop is
down-weighted by the robust kernel."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends.pgo.graph import GraphError, PoseGraph

ODO = [0.01] * 3 + [0.05] * 3  # rot rad, trans m
LOOP = [0.002] * 3 + [0.01] * 3


def _circle(n=24, radius=5.0):
    out = []
    for k in range(n + 1):
        a = 2 * math.pi * k / n
        T = np.eye(4)
        T[:2, :2] = [
            [math.cos(a + math.pi / 2), -math.sin(a + math.pi / 2)],
            [math.sin(a + math.pi / 2), math.cos(a + math.pi / 2)],
        ]
        T[:2, 3] = [radius * math.cos(a), radius * math.sin(a)]
        out.append(T)
    return np.array(out)


def _yaw(a):
    T = np.eye(4)
    T[:2, :2] = [[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]]
    return T


def _chain(truth, bias=0.0):
    g = PoseGraph()
    g.add_first(truth[0])
    for a, b in zip(truth[:-1], truth[1:]):
        g.add_next(np.linalg.inv(a) @ b @ _yaw(bias), ODO)
    return g


def test_exact_chain_is_recovered():
    truth = _circle()
    g = _chain(truth)
    np.testing.assert_allclose(g.poses(), truth, atol=1e-6)


def test_loop_factor_removes_drift():
    truth = _circle()
    g = _chain(truth, bias=0.02)  # 0.5 rad of heading drift around the circle
    before = np.linalg.norm(g.pose(24)[:3, 3] - truth[24][:3, 3])
    g.add_loop(0, 24, np.linalg.inv(truth[0]) @ truth[24], LOOP)
    after = np.linalg.norm(g.pose(24)[:3, 3] - truth[24][:3, 3])
    mid = np.linalg.norm(g.pose(12)[:3, 3] - truth[12][:3, 3])
    assert before > 2.0  # measured 2.2 m
    assert after < 0.05 * before
    assert mid < 0.5 * before  # the whole loop is straightened, not just its end


def test_one_wrong_loop_among_right_ones_is_down_weighted():
    truth = _circle()
    wrong = np.linalg.inv(truth[0]) @ truth[20]
    wrong[:3, 3] += [3.0, 0.0, 0.0]
    errors = {}
    for robust in (True, False):
        g = _chain(truth, bias=0.02)
        for i, j in ((0, 24), (1, 23), (2, 22)):
            g.add_loop(i, j, np.linalg.inv(truth[i]) @ truth[j], LOOP)
        g.huber_k = 1.345 if robust else 1e9  # an effectively quadratic kernel
        g.add_loop(0, 20, wrong, LOOP)
        errors[robust] = np.linalg.norm(g.pose(20)[:3, 3] - truth[20][:3, 3])
    assert errors[True] < 0.5 * errors[False]


def test_bad_calls_are_named():
    g = PoseGraph()
    with pytest.raises(GraphError, match="before add_first"):
        g.add_next(np.eye(4), ODO)
    g.add_first(np.eye(4))
    with pytest.raises(GraphError, match="add_first"):
        g.add_first(np.eye(4))
    with pytest.raises(GraphError, match="sigmas"):
        g.add_next(np.eye(4), [0.1] * 5)
    with pytest.raises(GraphError, match="keyframe 7"):
        g.add_loop(0, 7, np.eye(4), LOOP)
    bad = np.eye(4)
    bad[1, 3] = np.inf
    with pytest.raises(GraphError, match="relative pose of keyframe 1 to 0 is not finite"):
        g.add_next(bad, ODO)
    with pytest.raises(GraphError, match="no rotation"):
        g.add_next(np.diag([1.0, 1.0, 0.0, 1.0]), ODO)
    with pytest.raises(GraphError, match="loop closure's pose 0 <- 0 is not finite"):
        g.add_loop(0, 0, np.full((4, 4), np.nan), LOOP)
    assert g.n == 1
    with pytest.raises(GraphError, match="factorization"):
        PoseGraph(factorization="LU")


def test_qr_and_cholesky_agree():
    truth = _circle()
    qr = PoseGraph(factorization="QR")
    qr.add_first(truth[0])
    for a, b in zip(truth[:-1], truth[1:]):
        qr.add_next(np.linalg.inv(a) @ b @ _yaw(0.02), ODO)
    np.testing.assert_allclose(qr.poses(), _chain(truth, bias=0.02).poses(), atol=1e-9)


def _pitch(a):
    T = np.eye(4)
    T[[0, 0, 2, 2], [0, 2, 0, 2]] = [math.cos(a), math.sin(a), -math.sin(a), math.cos(a)]
    return T


def test_attitude_factors_hold_a_pitch_drift_level():
    """Odometry that pitches 0.1 deg per 1.5 m step on a level straight climbs 1.1 m in 30
    steps; gravity-direction factors keep roll and pitch, and so z, where they belong."""
    truth = [np.eye(4)]
    for _ in range(30):
        step = np.eye(4)
        step[0, 3] = 1.5
        truth.append(truth[-1] @ step)
    errors = {}
    for attitude in (False, True):
        g = PoseGraph()
        g.add_first(truth[0])
        for k in range(1, len(truth)):
            g.add_next(np.linalg.inv(truth[k - 1]) @ truth[k] @ _pitch(math.radians(-0.1)), ODO)
            if attitude:
                g.add_attitude(k, [0, 0, 1], [0, 0, 1], math.radians(0.1))
        errors[attitude] = abs(g.pose(30)[2, 3])
    assert errors[False] > 0.5  # measured 1.14 m
    assert errors[True] < 0.1 * errors[False]
    pitch = math.degrees(math.asin(-g.pose(30)[2, 0]))
    assert abs(pitch) < 0.3  # measured 0.003 deg, against 3 deg without


def test_bad_attitude_calls_are_named():
    g = PoseGraph()
    g.add_first(np.eye(4))
    with pytest.raises(GraphError, match="keyframe 3"):
        g.add_attitude(3, [0, 0, 1], [0, 0, 1], 0.01)
    with pytest.raises(GraphError, match="sigma = 0.0"):
        g.add_attitude(0, [0, 0, 1], [0, 0, 1], 0.0)
    with pytest.raises(GraphError, match="non-zero"):
        g.add_attitude(0, [0, 0, 0], [0, 0, 1], 0.01)


def test_floor_level_holds_z_against_a_pitch_drift():
    """The same drifting straight, this time with each keyframe measuring the floor 0.16 m below
    it (as a wheeled robot does): every observation is of the one level keyframe 0 found, which
    holds z and pitch where attitude factors alone leave a biased IMU's integral; yaw and x/y
    are left to the odometry."""
    floor = [0.0, 0.0, 1.0, 0.16]  # a x + b y + c z + d = 0 in base_link: z = -0.16
    truth = [np.eye(4)]
    for _ in range(30):
        step = np.eye(4)
        step[:2, 3] = [1.5, 0.02]
        truth.append(truth[-1] @ step)
    errors, levels = {}, set()
    for planes in (False, True):
        g = PoseGraph()
        g.add_first(truth[0])
        if planes:
            levels.add(g.observe_level(0, floor, [0, 0, 1], [0.003, 0.01]))
        for k in range(1, len(truth)):
            g.add_next(np.linalg.inv(truth[k - 1]) @ truth[k] @ _pitch(math.radians(-0.1)), ODO)
            if planes:
                levels.add(g.observe_level(k, floor, [0, 0, 1], [0.003, 0.01]))
        errors[planes] = abs(g.pose(30)[2, 3])
    assert errors[False] > 0.5  # measured 1.14 m
    assert errors[True] < 0.02
    assert levels == {0} and g.levels() == [pytest.approx(-0.16)]
    pitch = math.degrees(math.asin(-g.pose(30)[2, 0]))
    assert abs(pitch) < 0.05
    np.testing.assert_allclose(g.pose(30)[:2, 3], truth[30][:2, 3], atol=1e-3)
    yaw = math.atan2(g.pose(30)[1, 0], g.pose(30)[0, 0])
    assert abs(yaw) < 1e-4


def test_a_second_floor_level_and_a_slope():
    """A keyframe 0.5 m higher (a platform) sees a floor that is not the first one's; a plane
    tilted 15 deg in the odom frame (a ramp) is no level at all."""
    g = PoseGraph()
    g.add_first(np.eye(4))
    assert g.observe_level(0, [0, 0, 1, 0.16], [0, 0, 1], [0.003, 0.01]) == 0
    up = np.eye(4)
    up[:3, 3] = [2.0, 0.0, 0.5]
    g.add_next(up, ODO)
    assert g.observe_level(1, [0, 0, 1, 0.16], [0, 0, 1], [0.003, 0.01]) == 1
    assert g.levels() == [pytest.approx(-0.16), pytest.approx(0.34)]
    slope = [math.sin(math.radians(15)), 0.0, math.cos(math.radians(15)), 0.16]
    assert g.observe_level(1, slope, [0, 0, 1], [0.003, 0.01]) is None
    # a pallet's top 0.16 m above the floor, seen from keyframe 0: not where it stands, so it
    # starts no level (create=False), and match_level reads planes without adding factors
    top = [0, 0, 1, 0.0]
    assert g.match_level(g.pose(0), top, [0, 0, 1]) == (None, pytest.approx(0.0))
    assert g.observe_level(0, top, [0, 0, 1], [0.003, 0.01], create=False) is None
    assert len(g.levels()) == 2
    assert g.match_level(g.pose(1), [0, 0, 1, 0.2], [0, 0, 1]) == (1, pytest.approx(0.3))
    assert g.match_level(g.pose(1), slope, [0, 0, 1]) == (None, None)
    with pytest.raises(GraphError, match="unit normal"):
        g.observe_level(1, [0, 0, 2, 0.16], [0, 0, 1], [0.003, 0.01])
    with pytest.raises(GraphError, match="level sigmas"):
        g.observe_level(1, [0, 0, 1, 0.16], [0, 0, 1], [0.003])
    with pytest.raises(GraphError, match="keyframe 2"):
        g.observe_level(2, [0, 0, 1, 0.16], [0, 0, 1], [0.003, 0.01])


def _tilted_odometry_graph(threshold):
    """120 keyframes of 1.5 m with 15 deg turns, an odometry tilted by a body-fixed 0.4 deg
    pitch and 0.2 deg roll, and attitude factors from the untilted "up": no loop."""
    truth, heading, xy = [np.eye(4)], 0.0, np.zeros(2)
    for k in range(120):
        heading += math.radians(15.0) if k % 20 >= 14 else 0.0
        xy = xy + 1.5 * np.array([math.cos(heading), math.sin(heading)])
        T = _yaw(heading)
        T[:2, 3] = xy
        truth.append(T)
    tilt = np.eye(4)
    tilt[:3, :3] = Rotation.from_euler("zyx", [0.0, 0.4, 0.2], degrees=True).as_matrix()
    odo = [T @ tilt for T in truth]
    g = PoseGraph(relinearize_threshold=threshold)
    g.add_first(odo[0])
    for k in range(1, len(odo)):
        g.add_next(np.linalg.inv(odo[k - 1]) @ odo[k], [0.004] * 3 + [0.02] * 3)
        g.add_attitude(k, [0, 0, 1], truth[k][:3, :3].T @ [0, 0, 1], math.radians(0.3))
    return g


def test_a_fine_relinearisation_threshold_reaches_the_batch_optimum():
    """iSAM2 relinearises a keyframe only when its update exceeds the threshold. At 0.01 rad
    (0.57 deg, above every sigma here) the incremental solution stays off the batch
    optimum by 0.064 deg of yaw and 2.4 cm (measured) without any loop; at 1e-4 by 0.004 deg
    and 1.2 mm."""
    import gtsam

    def yaw_deg(P):
        return np.degrees(np.arctan2(P[:, 1, 0], P[:, 0, 0]))

    off = {}
    for threshold in (0.01, 1e-4):
        g = _tilted_odometry_graph(threshold)
        factors, start = g.isam.getFactorsUnsafe(), g.isam.calculateEstimate()
        batch = gtsam.LevenbergMarquardtOptimizer(factors, start).optimize()
        best = np.array([batch.atPose3(k).matrix() for k in range(g.n)])
        P = g.poses()
        off[threshold] = (
            np.abs((yaw_deg(P) - yaw_deg(best) + 180.0) % 360.0 - 180.0).max(),
            np.linalg.norm(P[:, :2, 3] - best[:, :2, 3], axis=1).max(),
        )
    assert off[0.01][0] > 0.02 and off[0.01][1] > 0.005  # the stale linearisation
    assert off[1e-4][0] < 0.005 and off[1e-4][1] < 0.002
