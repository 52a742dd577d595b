"""Geometric verification: ICP recovers a known offset and passes; a corridor (nothing along
its axis) is refused as degenerate; a different place is refused on fitness."""

import math

import numpy as np
import pytest

from slamgym.evaluation.frontends.pgo.keyframes import voxel_down
from slamgym.evaluation.frontends.pgo.verification import (
    Checks,
    VerificationError,
    agrees,
    cloud,
    verify,
    yaw_of,
)

CORRIDOR = (np.array([-60.0, -1.7, -0.1]), np.array([60.0, 1.7, 2.8]))  # ends out of range


def _cloud(world, T, **kw):
    return cloud(voxel_down(world.scan_points_base(T, **kw), 0.2))


def test_icp_recovers_a_revisit_offset(world):
    a = world.pose2d(-2.0, 0.0, 0.2)
    b = world.pose2d(-1.6, 0.3, 0.2 + math.radians(8.0))  # the revisit, 0.5 m and 8 deg off
    true = np.linalg.inv(a) @ b  # a<-b
    guess = true @ world.pose2d(0.3, -0.2, math.radians(3.0))  # what drifted odometry predicts
    rng = np.random.default_rng(0)
    result = verify(_cloud(world, b, rng=rng), _cloud(world, a, rng=rng), guess)
    assert result.accepted and result.reason == "ok"
    err = np.linalg.inv(true) @ result.T
    assert np.linalg.norm(err[:3, 3]) < 0.03  # measured ~1 cm
    assert abs(math.degrees(yaw_of(err))) < 0.3
    assert result.fitness > 0.8 and result.rmse < 0.03
    assert agrees(result.T, guess, 0.5, math.radians(4.0))
    assert not agrees(result.T, guess, 0.2, math.radians(4.0))


def test_corridor_is_degenerate(world):
    kw = {"room": CORRIDOR, "obstacles": []}
    a = world.pose2d(0.0, -0.6, 0.0)
    b = world.pose2d(1.0, -0.6, 0.0)
    result = verify(_cloud(world, b, **kw), _cloud(world, a, **kw), np.eye(4))
    # ICP fits perfectly wherever it is along the walls: fitness alone would accept it
    assert result.fitness > 0.9 and result.rmse < 0.03
    assert not result.accepted and result.reason == "degenerate"
    assert result.constraint < 0.05  # measured 0.037; the room: 0.35


def test_a_different_place_fails_fitness(world):
    a = world.pose2d(-6.0, -1.0, 0.0)
    b = world.pose2d(8.0, 3.0, 0.0)
    # a false candidate: place recognition claims b is a, ICP starts from "same place"
    result = verify(_cloud(world, b), _cloud(world, a), np.eye(4))
    assert not result.accepted and result.reason in ("fitness", "rmse")


def test_bad_input_is_named():
    with pytest.raises(VerificationError, match="max_correspondence"):
        Checks(max_correspondence=0.0)
    with pytest.raises(VerificationError, match="min_fitness"):
        Checks(min_fitness=1.5)
    with pytest.raises(VerificationError, match="M >= 10"):
        cloud(np.zeros((3, 3)))
