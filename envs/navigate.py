"""NavigateEnv: drive the SlamEnv robot to goals drawn in the free space of a scenario's hall."""

from __future__ import annotations

import math

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding

from slamgym import constants as C
from slamgym.envs.actions import action_pair
from slamgym.envs.collision import CollisionTest, RobotFootprint
from slamgym.envs.conditions import edits_scene
from slamgym.envs.free_space import FreeSpace, build_free_space, draw_task, scenario_free_space
from slamgym.envs.navigate_args import check_arguments
from slamgym.envs.scene_edits import flat_model
from slamgym.envs.sensor_rig import SensorRig
from slamgym.envs.sim import HallSim, parse_start_pose, pose_matrix, tipped_over
from slamgym.envs.variation import Variation, draw_episode, variation_profile
from slamgym.frontend import FrontendSpec, make_frontend
from slamgym.realism import Realism, draw_unit, realism_profile, unit_rng
from slamgym.sensors.encoders import WheelEncoders
from slamgym.sensors.imu import ImuConfig
from slamgym.sensors.laser_scan import LaserScan
from slamgym.sensors.lidar import LidarConfig

#: the VLP-16 rings cast for the scan (deg): the four lowest-looking of the sensor's 16; the
#: upper rings only see what is taller than the sensor (0.96 m), which the lower ones see too
SCAN_RINGS_DEG = (-15.0, -11.0, -7.0, -3.0)
#: metres of clearance added to the robot's bounding radius when drawing starts and goals
SPAWN_MARGIN = 0.15
#: SlamEnv's encoders (ticks per revolution)
ENCODER_TICKS = 4096


class NavigateEnv(gym.Env):
    """Point-goal navigation in the iiLab-like hall with the SlamEnv robot and physics.

    Each episode starts the robot at a random pose in free space and draws a goal in free space
    ``goal_distance`` metres away (straight line); the robot must drive there without touching
    anything. Physics is exactly :class:`~slamgym.envs.slam_env.SlamEnv`'s, a
    :class:`~slamgym.envs.sim.HallSim` (same scene, robot, motors, 5 ms timestep, 20 substeps
    per 0.1 s step); what is lighter is the sensing: no IMU, no
    camera, and instead of the 28,800-ray spinning VLP-16 scan a 360-beam laser scan cast at the
    end of each step (:class:`~slamgym.sensors.laser_scan.LaserScan`, ~1/20 of the cost).
    ``env.unwrapped.sim`` is the :class:`~slamgym.envs.sim.HallSim`, ``env.unwrapped.scan`` the
    laser scan.

    **Action** ``Box(2,) float32`` in [-1, 1], scaled to ``cmd_vel`` and clipped:

    ====  ==========================  ==============================  =====
    idx   meaning                     maps to                         unit
    ====  ==========================  ==============================  =====
    0     linear velocity             ``a0 * max_linear_speed`` (1.0)  m/s
    1     angular velocity            ``a1 * max_angular_speed`` (1.5) rad/s
    ====  ==========================  ==============================  =====

    NaN/inf, a wrong shape or a non-real dtype raises
    :class:`~slamgym.envs.actions.ActionError` (a ``ValueError``) before anything is stepped.

    **Observation** ``Box(365,) float32``:

    ==========  ====================================================================  ========
    index       content                                                               range
    ==========  ====================================================================  ========
    0 … 359     laser scan: beam k looks k degrees counter-clockwise from the robot's   [0, 1]
                forward axis; horizontal range to the nearest return / ``scan_range``
                (10 m); 1 = nothing within range. Built like ROS
                ``pointcloud_to_laserscan``: the VLP-16 rings ``scan_rings_deg`` (-15,
                -11, -7, -3°) are cast from the sensor at 1° azimuth steps, returns
                outside the sensor's 0.9-100 m range or lower than 5 cm (the floor) or
                higher than 1.3 m (what the robot passes under) are dropped, and each
                beam keeps the nearest return over the rings. Range noise is the
                LiDAR's (σ = 2 cm). The VLP-16 does not see below -15°: an obstacle
                lower than the robot's body is invisible within ~2-3.5 m.
    360         distance to the goal / ``scan_range``                                 [0, ∞)
    361, 362    cos, sin of the goal's bearing in base_link (0 = straight ahead)      [-1, 1]
    363         linear velocity / ``max_linear_speed``, from the wheel encoders        ℝ
    364         angular velocity / ``max_angular_speed``, from the wheel encoders      ℝ
    ==========  ====================================================================  ========

    With ``pose_source="ground_truth"`` (default) entries 360-362 come from the simulator's
    pose; with ``pose_source="slam"`` from the estimate of the SLAM front-end ``frontend``
    (a registry name, e.g. ``"wheel"``, ``"kiss-icp"``): the front-end sees the robot's sensor
    observation only, its odom frame is the start pose, and the robot knows where it started
    (goal and start pose are in the world frame), so the goal is placed with
    ``world<-start @ odom<-base_link (estimate)``. Drift then misleads the policy as it would a
    real robot. The ``wheel`` front-end only reads the encoders, which the light step provides;
    any other front-end gets SlamEnv's full sensor step (VLP-16 scan, IMU: ~100 steps/s).

    **Reward** (per step): ``progress_weight`` × metres the true distance to the goal shrank
    (1.0) − ``time_penalty`` (0.01); plus ``goal_reward`` (+10) on reaching the goal and
    −``collision_penalty`` (10) on a collision. Reward and episode end always use the true pose
    (the simulator's privilege; the policy only sees the observation).

    **Episode end**: terminated when the base_link origin is within ``goal_tolerance`` (0.5 m)
    of the goal (``info["is_success"]``), on a collision (``info["collision"]``: a contact of a
    robot collision geom, group 3, with a static geom, group 0, whose normal is more than 45°
    from vertical, i.e. a push rather than support by the floor or a ramp, checked at the end of
    the step; or, in Dynamic, a pedestrian's body closer than its radius to the robot's
    collision boxes) or when the robot tips over (roll or pitch > 60°); truncated after
    ``max_steps`` (300 steps = 30 s). A diverged simulation raises ``PhysicsError``.

    **Info**: ``time`` (s), ``ground_truth`` (as SlamEnv: ``pose`` 4×4 world<-base_link,
    velocities), ``goal`` (2,) world xy (m), ``goal_distance_m`` (true), ``is_success``,
    ``collision``, ``collision_with`` (geom name or None), ``path_length_m`` (ground-truth
    metres driven this episode), ``pose_estimate`` (4×4 world<-base_link the observation used).

    **Reset options**: ``start_pose`` (x m, y m, yaw rad) and ``goal`` (x m, y m) replace the
    drawn ones (world frame; not checked against free space).

    **Arguments**: ``scenario`` ("Static", ...), ``goal_distance`` ((min, max) m, (2, 8)),
    ``goal_tolerance`` (m, 0.5), ``max_steps`` (300), ``max_linear_speed`` (m/s, 1.0, at most
    1.5), ``max_angular_speed`` (rad/s, 1.5, at most 1.5), ``scan_range`` (m, 10),
    ``scan_rings_deg`` (VLP-16 ring elevations), ``scan_noise_std`` (m, the LiDAR's 0.02 when
    None), ``pose_source`` ("ground_truth" | "slam"),
    ``frontend`` (registry name, "wheel"), ``progress_weight``, ``time_penalty``,
    ``goal_reward``, ``collision_penalty``, ``profile`` (``"realistic"`` | ``"ideal"`` | a
    :class:`~slamgym.realism.Realism`: each episode's robot gets its own tyres on the hall's
    uneven floor, and with ``pose_source="slam"`` its own LiDAR and IMU errors; the laser scan
    itself is nominal, cast against the same floor),
    ``variation`` (``"seeded"``: the people start anywhere on their loops and walk at 0.93 …
    1.07 × 0.8 m/s, see SlamEnv; ``"none"``: the scenario's walks; ``episode_draws``), and
    SlamEnv's scenario conditions (``pedestrians``, ``pedestrian_speed``, ``zone_friction``,
    ``ramp_angle``, ``corridor_length``; the goals are drawn in the changed scene's free space).

    **Version history**: v0, first release; the realism profile (default ``"realistic"``); the
    seeded variation of the people's walks (default ``"seeded"``).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        scenario: str = "Static",
        goal_distance: tuple[float, float] = (2.0, 8.0),
        goal_tolerance: float = 0.5,
        max_steps: int = 300,
        max_linear_speed: float = 1.0,
        max_angular_speed: float = 1.5,
        scan_range: float = 10.0,
        scan_rings_deg: tuple[float, ...] = SCAN_RINGS_DEG,
        scan_noise_std: float | None = None,
        pose_source: str = "ground_truth",
        frontend: str = "wheel",
        progress_weight: float = 1.0,
        time_penalty: float = 0.01,
        goal_reward: float = 10.0,
        collision_penalty: float = 10.0,
        render_mode: str | None = None,
        profile: str | Realism = "realistic",
        variation: str | Variation = "seeded",
        pedestrians: int | None = None,
        pedestrian_speed: float | None = None,
        zone_friction: float | None = None,
        ramp_angle: float | None = None,
        corridor_length: float | None = None,
    ) -> None:
        self.realism = realism_profile(profile)
        self.variation = variation_profile(variation)
        lo, hi = check_arguments(
            goal_distance, goal_tolerance, scan_range, max_steps, max_linear_speed,
            max_angular_speed, pose_source, render_mode, scan_noise_std,
        )  # fmt: skip
        conditions = {
            "pedestrians": pedestrians, "pedestrian_speed": pedestrian_speed,
            "zone_friction": zone_friction, "ramp_angle": ramp_angle,
            "corridor_length": corridor_length,
        }  # fmt: skip
        self.sim = sim = HallSim(scenario, floor=self.realism.floor, conditions=conditions)
        self.conditions = dict(sim.conditions)
        self.render_mode = render_mode
        self.goal_distance = (lo, hi)
        self.goal_tolerance = float(goal_tolerance)
        self.max_steps = max_steps
        self.speed_scale = np.array([max_linear_speed, max_angular_speed])
        self._speed = (float(max_linear_speed), float(max_angular_speed))
        self.pose_source = pose_source
        self.weights = (progress_weight, time_penalty, goal_reward, collision_penalty)

        # pose_source="slam": the front-end reads the robot's sensors; "wheel" only needs the
        # encoders, which the light step provides, any other gets SlamEnv's full sensor step.
        self.frontend = None
        self.sensors: SensorRig | None = None
        self._full_sensing = False
        self.encoders = WheelEncoders(ENCODER_TICKS)
        if pose_source == "slam":
            self.frontend = make_frontend(frontend)
            self.sensors = SensorRig(sim, LidarConfig(), ImuConfig(), ENCODER_TICKS, None)
            self.sensors.set_driver_offsets(self.realism)
            self.encoders = self.sensors.encoders
            self._frontend_spec = FrontendSpec.from_env(self.sensors)
            self._full_sensing = frontend != "wheel"

        # The light step reads no MuJoCo sensor (the IMU is the rig's), so it skips their
        # computation (the accelerometer's extra dynamics pass), and it skips the constraint
        # islands' bookkeeping (one robot: one island); the physics is the same bit for bit
        # (tested). Reset settles with both on, as SlamEnv does.
        m = sim.model
        self._flags_sensing = int(m.opt.disableflags)
        self._flags_light = self._flags_sensing | (
            0
            if self._full_sensing
            else int(mujoco.mjtDisableBit.mjDSBL_SENSOR | mujoco.mjtDisableBit.mjDSBL_ISLAND)
        )
        self.footprint = RobotFootprint(m, sim.base_body)
        self.robot_centre = self.footprint.centre  # in base_link, m
        self.robot_radius = self.footprint.radius
        clearance = round(self.robot_radius + SPAWN_MARGIN, 3)
        if edits_scene(self.conditions):  # another scene: its own free space (not cached)
            flat = flat_model(sim.scenario, self.conditions)
            self.free_space: FreeSpace = build_free_space(flat, clearance)
        else:
            self.free_space = scenario_free_space(sim.scenario.scene, clearance)
        self.free_cells = self.free_space.cell_centres()
        lidar = LidarConfig()
        self.scan = LaserScan(
            m, sim.data, sim.extrinsics["lidar"], tuple(float(e) for e in scan_rings_deg),
            scan_range, lidar.range_noise_std if scan_noise_std is None else scan_noise_std,
            lidar.min_range, lidar.max_range,
        )  # fmt: skip
        self.scan_range = self.scan.scan_range
        self.collision = CollisionTest(m, self.footprint, people=bool(len(sim.ped_mocap_ids)))
        self._wheel_q = tuple(int(i) for i in sim.wheel_qpos)

        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        low = np.concatenate([np.zeros(360), [0.0, -1.0, -1.0, -np.inf, -np.inf]])
        high = np.concatenate([np.ones(360), [np.inf, 1.0, 1.0, np.inf, np.inf]])
        self.observation_space = spaces.Box(low.astype(np.float32), high.astype(np.float32))
        self.goal = np.zeros(2)
        self.steps = 0
        self.unit = None
        self.episode_draws = None
        self._mat = np.zeros(9)

    # --- Gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        rng = self.np_random
        start, yaw, goal = draw_task(
            rng, self.free_space, self.free_cells, self.robot_centre, self.goal_distance
        )
        if options and options.get("start_pose") is not None:
            x, y, yaw = parse_start_pose(options["start_pose"])
            start = np.array([x, y])
        if options and options.get("goal") is not None:
            goal = np.asarray(options["goal"], dtype=float).reshape(2)
        # the sensors' noise stream of this episode, apart from the task's
        self._sensor_rng = seeding.np_random(int(rng.integers(2**31)))[0]
        sim = self.sim
        self.unit = None  # the ideal profile draws nothing
        if not self.realism.is_ideal:
            self.unit = draw_unit(self.realism, unit_rng(rng))
            sim.set_tyres(self.unit.wheel_radius_m, self.unit.contact_offset_m)
        if self.sensors is not None:
            self.sensors.set_unit(self.realism, self.unit)
        walks, cruise = sim.pedestrians.nominal_walks, sim.scenario.cruise_speed
        self.episode_draws = draws = draw_episode(self.variation, cruise, walks, rng)
        sim.pedestrians.set_walks(draws.walker_phase_m, draws.walker_speed)
        sim.model.opt.disableflags = self._flags_sensing
        sim.reset(start[0], start[1], yaw)
        if self.sensors is not None:
            sensor_obs, _ = self.sensors.reset(self._sensor_rng)
        else:
            self.encoders.reset(sim.data.qpos[sim.wheel_qpos])
        sim.model.opt.disableflags = self._flags_light
        self.goal = goal
        self._goal_xy = goal.tolist()
        self.steps = 0
        self._path = 0.0
        self._wheels = self.encoders.read(sim.data.qpos[sim.wheel_qpos]).tolist()
        self._T0 = sim.base_pose()
        self._xy = self._T0[:2, 3].tolist()
        if self.frontend is not None:
            self.frontend.reset(self._frontend_spec)
            estimate = self.frontend.update(sensor_obs, float(sim.data.time))
            self._odom_base = np.asarray(estimate, float)
        self._dist = self._true_distance(*self._xy)
        obs, est = self._observe(self._T0, (0.0, 0.0))
        return obs, self._info(self._T0, est, self._dist, False, None)

    def step(self, action):
        if not hasattr(self, "_path"):
            raise RuntimeError("NavigateEnv.step() called before reset(); call env.reset() first")
        a0, a1 = action_pair(action, "2 finite numbers in [-1, 1]")
        # plain floats: the same IEEE clip and products as numpy's on the (2,) array, cheaper
        v = min(max(a0, -1.0), 1.0) * self._speed[0]
        w = min(max(a1, -1.0), 1.0) * self._speed[1]
        sim = self.sim
        d = sim.data
        if self._full_sensing:
            # SlamEnv's step: cmd_vel as float32, the rig's substeps and sensors
            sim.set_cmd_vel(float(np.float32(v)), float(np.float32(w)))
            sensor_obs = self.sensors.step(self._sensor_rng)[0]
            wheels = sensor_obs["wheels"].tolist()
        else:
            sim.set_cmd_vel(v, w)
            sim.step_to_scan_end()
            qpos = d.qpos
            wheels = self.encoders.read_pair(
                qpos.item(self._wheel_q[0]), qpos.item(self._wheel_q[1])
            )
            sensor_obs = {"wheels": np.array(wheels)} if self.frontend is not None else None
        self.steps += 1
        T = self._pose()
        x, y = T[:2, 3].tolist()
        dx, dy = x - self._xy[0], y - self._xy[1]
        self._xy = (x, y)
        self._path += math.sqrt(dx * dx + dy * dy)
        (l1, r1), (l0, r0) = wheels, self._wheels
        self._wheels = (l1, r1)
        # wheel rim speeds (m/s), then base_link's linear and angular velocity
        dl = (l1 - l0) * C.WHEEL_RADIUS / C.LIDAR_PERIOD
        dr = (r1 - r0) * C.WHEEL_RADIUS / C.LIDAR_PERIOD
        vel = (0.5 * (dl + dr), (dr - dl) / C.WHEEL_BASE)
        if self.frontend is not None:
            self._odom_base = np.asarray(self.frontend.update(sensor_obs, float(d.time)), float)
        obs, est = self._observe(T, vel)

        dist = self._true_distance(x, y)
        w_prog, w_time, r_goal, r_coll = self.weights
        reward = w_prog * (self._dist - dist) - w_time
        self._dist = dist
        if self._full_sensing:  # the rig placed the people at its last substep's start
            hit = self.collision.check(d, T, people_xy=sim.pedestrians.poses(float(d.time))[0])
        else:  # placed at the step's end time by step_to_scan_end
            hit = self.collision.check(d, T, people_rows=sim.ped_mocap_ids)
        tipped = tipped_over(T)
        success = dist <= self.goal_tolerance and hit is None
        if success:
            reward += r_goal
        if hit is not None:
            reward -= r_coll
        terminated = success or hit is not None or tipped
        truncated = self.steps >= self.max_steps and not terminated
        info = self._info(T, est, dist, success, hit)
        info["tipped_over"] = tipped
        return obs, float(reward), bool(terminated), bool(truncated), info

    # --- pieces -----------------------------------------------------------------------------
    def _pose(self) -> np.ndarray:
        """world<-base_link now (4x4), from the free joint (MuJoCo's quaternion to matrix)."""
        q = self.sim.free_qpos
        qpos = self.sim.data.qpos
        mujoco.mju_quat2Mat(self._mat, qpos[q + 3 : q + 7])
        return pose_matrix(self._mat, qpos, q)

    def _true_distance(self, x: float, y: float) -> float:
        """Metres from base_link's (x, y) to the goal (plain floats: this runs every step)."""
        dx, dy = x - self._goal_xy[0], y - self._goal_xy[1]
        return math.sqrt(dx * dx + dy * dy)

    def _estimate(self, T: np.ndarray) -> np.ndarray:
        """world<-base_link as the robot believes it: truth, or start pose @ front-end estimate."""
        if self.frontend is None:
            return T
        return self._T0 @ self._odom_base

    def _observe(self, T: np.ndarray, vel: tuple[float, float]):
        est = self._estimate(T)
        (r00, r01, _, x), (r10, r11, _, y) = est[:2].tolist()
        gx, gy = self._goal_xy[0] - x, self._goal_xy[1] - y
        rx, ry = r00 * gx + r10 * gy, r01 * gx + r11 * gy  # the goal in base_link (xy block's R^T)
        dist = math.hypot(rx, ry)
        bearing = math.atan2(ry, rx)
        obs = np.empty(365, dtype=np.float32)
        obs[:360] = self.scan.cast(self.sim.data, T, self.np_random)
        obs[360] = dist / self.scan_range
        obs[361] = math.cos(bearing)
        obs[362] = math.sin(bearing)
        obs[363] = vel[0] / self._speed[0]
        obs[364] = vel[1] / self._speed[1]
        return obs, est

    def _info(self, T, est, dist, success, hit) -> dict:
        linear, angular = self.sim.twist(T)
        return {
            "time": float(self.sim.data.time),
            "ground_truth": {"pose": T, "linear_velocity": linear, "angular_velocity": angular},
            "goal": self.goal.copy(),
            "goal_distance_m": dist,
            "is_success": bool(success),
            "collision": hit is not None,
            "collision_with": hit,
            "path_length_m": self._path,
            "pose_estimate": est,
        }

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return self.sim.render_chase()

    def close(self) -> None:
        if self.sensors is not None:
            self.sensors.close()
        self.sim.close()
