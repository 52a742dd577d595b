"""What holds z, roll and pitch: ground motion, attitude factors and floor levels.

The default odometry sees no floor (its points below 0.15 m are cropped), so nothing in its
scans fixes height or tilt. Three parts do, each switched by a :class:`.config.PgoConfig` field:

* :class:`GroundMotion` (``ground``): scan by scan, the odometry's step keeps its rotation and
  x / y, and its rise becomes :func:`.keyframes.ground_motion`'s, that of the chord a wheeled
  robot drives along its heading. While the robot pitches faster than
  ``ground_max_pitch_rate_deg`` it turns about a wheel's contact instead (a ramp's foot), and
  the odometry's own rise is kept.
* :class:`Attitude` (``attitude="imu"``): at each keyframe the IMU's own attitude estimate
  gives its roll and pitch (only its "up" direction is used, never its yaw).
* :class:`FloorLevels` (``floor``): each scan's ground-like planes
  (:func:`.keyframes.floor_planes`), fitted in that scan's own frame. At a keyframe, a plane
  that is level by the graph's rotation and within ``floor_match_m`` of a known level's height
  observes that level (the keyframe's height and tilt). A plane base_link stands on (at
  keyframe 0's height over the floor, to 3 cm) that matches no level starts a new one; a
  pallet's top seen from the floor never does. With ``floor_output`` every output is moved
  along "up" onto the level its scan's floor plane gives.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends.base import imu_samples
from slamgym.evaluation.frontends.pgo.config import PgoConfig
from slamgym.evaluation.frontends.pgo.graph import PoseGraph
from slamgym.evaluation.frontends.pgo.keyframes import floor_planes, ground_motion
from slamgym.transforms import quat_to_mat

UP = np.array([0.0, 0.0, 1.0])
STAND_TOLERANCE = 0.03  # m: a plane this close to keyframe 0's floor height is stood on


class GroundMotion:
    """The odometry with its rise rebuilt scan by scan (``pose``: odom<-base_link, None until
    the first observation)."""

    def __init__(self, cfg: PgoConfig) -> None:
        self.enabled = cfg.ground
        self.max_pitch_rate = math.radians(cfg.ground_max_pitch_rate_deg)  # rad/s
        self.pose: np.ndarray | None = None
        self._time = 0.0

    def start(self, odom: np.ndarray, time: float) -> None:
        """Begin at the odometry's pose ``odom`` at ``time`` (s)."""
        self.pose, self._time = odom, float(time)

    def advance(self, prev: np.ndarray, odom: np.ndarray, time: float) -> None:
        """The odometry moved from ``prev`` to ``odom`` by ``time`` (s)."""
        if self.pose is None:
            self.start(odom, time)
        dt, self._time = time - self._time, float(time)
        self.pose = self.pose @ self._step(np.linalg.inv(prev) @ odom, dt)

    def _step(self, step: np.ndarray, dt: float) -> np.ndarray:
        """One scan's step with its rise rebuilt, unless the robot pitches too fast. Per scan,
        not per keyframe step: the chord is exact only for a constant pitch rate."""
        if not self.enabled:
            return step
        rate = abs(Rotation.from_matrix(step[:3, :3]).as_rotvec()[1]) / max(dt, 1e-6)
        if rate > self.max_pitch_rate:
            return step
        return ground_motion(step)


class Attitude:
    """Roll and pitch factors from the IMU's attitude estimate. ``R_bi``: base_link<-imu
    rotation; ``up_odom``: "up" in the odom frame, from keyframe 0 (None before it)."""

    def __init__(self, cfg: PgoConfig, graph: PoseGraph, R_bi: np.ndarray) -> None:
        self.sigma = math.radians(cfg.attitude_sigma_deg)
        self.graph = graph
        self.R_bi = R_bi
        self.up_odom: np.ndarray | None = None
        self._quat: np.ndarray | None = None  # the IMU's latest world<-imu (w, x, y, z)

    def read(self, obs: dict[str, Any]) -> None:
        """Keep the attitude of the observation's latest IMU sample (the last one while a
        recording's revolutions bring none, or only samples without an orientation)."""
        missing = "slamgym-pgo with attitude='imu' needs obs['imu'] (or attitude='off')"
        imu = imu_samples(obs, missing, allow_empty=True)
        if len(imu) and np.any(imu[-1, 6:10]):
            self._quat = imu[-1, 6:10].copy()

    def add(self, k: int) -> bool:
        """At keyframe ``k``: its attitude factor (True), or, at the first keyframe with an
        attitude (keyframe 0 in the simulator), ``up_odom``."""
        if self._quat is None:
            return False
        up = self.R_bi @ (quat_to_mat(self._quat).T @ UP)  # "up" in base_link
        if self.up_odom is None:  # keyframe 0: the odom frame is its base_link
            self.up_odom = self.graph.pose(k)[:3, :3] @ up
            return False
        self.graph.add_attitude(k, self.up_odom, up, self.sigma)
        return True


class FloorLevels:
    """Floor-level factors at keyframes and the output's height on a level (LeGO-LOAM's ground
    step). ``planes``: the latest buffered scan's floor planes (a, b, c, d) in its base_link."""

    def __init__(self, cfg: PgoConfig, graph: PoseGraph) -> None:
        self.enabled = cfg.floor
        self.graph = graph
        self.max_angle = math.radians(cfg.floor_match_deg)
        self.max_distance = cfg.floor_match_m
        self.sigmas = (math.radians(cfg.floor_sigma_deg), cfg.floor_sigma_d)  # tilt, height
        self.planes: list[np.ndarray] = []
        self.stand_d: float | None = None  # base_link's height over the floor it stands on

    def scan(self, points: np.ndarray | None) -> None:
        """This scan's floor planes from its deskewed ``points`` in base_link (None: a sparse
        scan, no planes). Fitted in the scan's own frame: a submap would smear the odometry's
        scan-to-scan z jitter into them."""
        self.planes = floor_planes(points) if self.enabled and points is not None else []

    def observe(self, k: int, up: np.ndarray) -> int:
        """Keyframe ``k``'s factors from the latest planes; returns how many matched a level."""
        if self.planes and self.stand_d is None:  # keyframe 0 stands on the hall floor
            self.stand_d = float(self.planes[0][3])
        matched = 0
        for plane in self.planes:
            level = self.graph.observe_level(
                k,
                plane,
                up,
                list(self.sigmas),
                max_angle=self.max_angle,
                max_distance=self.max_distance,
                create=self._stands_on(plane),
            )
            matched += level is not None
        return matched

    def on_floor(self, pose: np.ndarray, up: np.ndarray) -> np.ndarray:
        """``pose`` moved along ``up`` to the height the latest scan's floor plane gives it on a
        known level (unchanged off a level): the odometry's z jitters between keyframes, the
        floor under the robot does not."""
        for plane in sorted(self.planes, key=lambda m: abs(m[3] - (self.stand_d or 0.0))):
            level, height = self.graph.match_level(
                pose, plane, up, self.max_angle, self.max_distance
            )
            if level is not None:
                out = pose.copy()
                out[:3, 3] += (self.graph.levels()[level] - height) * up
                return out
        return pose

    def _stands_on(self, plane: np.ndarray) -> bool:
        """Whether base_link stands on ``plane``: only such a plane starts a level."""
        return self.stand_d is not None and abs(float(plane[3]) - self.stand_d) < STAND_TOLERANCE
