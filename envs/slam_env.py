"""SlamEnv: the Modular-E-like robot in the iiLab-like hall, one scenario per registered id."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from slamgym import constants as C
from slamgym.envs.actions import action_pair
from slamgym.envs.registration import episode_steps
from slamgym.envs.route import RouteTracker
from slamgym.envs.scenarios import get_scenario
from slamgym.envs.sensor_rig import SensorRig
from slamgym.envs.sim import HallSim, parse_start_pose, tipped_over
from slamgym.envs.variation import (
    DriveParams,
    Variation,
    draw_episode,
    start_pose,
    variation_profile,
)
from slamgym.realism import Realism, draw_unit, realism_profile, unit_rng
from slamgym.sensors.camera import CameraConfig
from slamgym.sensors.imu import ImuConfig
from slamgym.sensors.lidar import LidarConfig


class SlamEnv(gym.Env):
    """A synthetic 3D-SLAM sequence: drive the route, sense like the real robot, know the truth.

    One step is one revolution of the VLP-16 (0.1 s, 20 physics steps of 5 ms).

    **Action** ``Box(2,) float32``, like ROS ``cmd_vel``; out-of-range values are clipped:

    ====  ==========================  ========  =====
    idx   meaning                     range     unit
    ====  ==========================  ========  =====
    0     linear velocity v           ±1.5      m/s
    1     angular velocity ω          ±1.5      rad/s
    ====  ==========================  ========  =====

    The differential-drive controller turns it into wheel speeds ``(v ∓ ω b / 2) / r`` (wheel
    base b = 0.62 m, radius r = 0.16 m) for velocity-controlled, torque-limited (50 N m) motors.
    NaN/inf, a wrong shape or a non-real dtype (strings, complex, objects) raises
    :class:`~slamgym.envs.actions.ActionError` (a ``ValueError``) before anything is stepped.

    **Observation** ``Dict``:

    ===========  ======================  ====================================================
    key          shape, dtype            content
    ===========  ======================  ====================================================
    ``lidar``    (16, 1800) float32      VLP-16 ranges (m); row = ring, -15° … +15°, 2° apart;
                                         column = azimuth in firing order (0.2° steps,
                                         clockwise from the rear); 0.0 = no return.
    ``imu``      (20, 10) float32        the step's 200 Hz samples: gyro xyz (rad/s),
                                         accelerometer xyz (m/s², gravity included),
                                         orientation quaternion wxyz (the IMU's filter).
    ``wheels``   (2,) float64            cumulative left/right encoder angle (rad), quantised.
    ``camera``   (800, 800, 3) uint8     front RGB frame (only with ``camera=True``).
    ``lidar_``   (16, 1800) uint8        each return's calibrated reflectivity, 0-100 for
    ``intensity``                        diffuse surfaces (100 ρ cos θ, VLP-16 manual §6.1);
                                         0 = no return (only when the profile models the
                                         echo, e.g. the realistic one).
    ===========  ======================  ====================================================

    The LiDAR spins while the robot moves: column c is cast from the pose the sensor has at
    ``c * 0.1 / 1800`` s after the step began and is expressed in that instant's sensor frame, so
    a scan taken while turning is distorted as a real one is. ``lidar_points(ranges)`` gives the
    points with their firing time and ring; ``lidar_intensity(ranges)`` the seed's synthetic
    intensity (255 (1 - r / 100 m)), for profiles without the echo model.

    **Info**: ``time`` (sim time at the end of the step, s); ``ground_truth`` = ``{"pose":
    (4,4) world<-base_link, "linear_velocity": (3,) m/s, "angular_velocity": (3,) rad/s}`` (both
    in the world frame); ``imu_time`` (20,) the stamps of the IMU samples; ``camera_frames``
    (list of ``(time, image)``, every 30 Hz frame of the step, camera on only); ``laps_completed``
    and ``route_progress_m``; ``diagnostics`` = ``{"wheel_slip": (2,) longitudinal slip ratio of
    the driven wheels in this step, "wheel_travel_m", "ground_travel_m", "tipped_over"}``.

    **Reward**: metres of route progress made in the step (the envs are for data generation and
    SLAM evaluation; navigation tasks live in ``slamgym/Navigate-v0``).

    **Episode end**: terminated when ``laps`` laps of the route are done (every route gate
    passed, see :class:`~slamgym.envs.route.RouteTracker`) or the robot tips over (roll or pitch
    beyond 60°, ``diagnostics["tipped_over"]``); truncated after 1.5 x the seed's Table 3.2
    duration scaled to ``laps`` (the registered ``max_episode_steps`` is that for 2 laps: pass
    ``max_episode_steps=episode_steps(name, laps)`` to ``gym.make`` for more than 3 laps).
    A diverged simulation raises :class:`slamgym.physics.PhysicsError`; it is never reset.

    **Arguments**: ``scenario`` (name, e.g. ``"Static"``), ``laps`` (float > 0, default 2),
    ``camera`` (bool), ``lidar`` (:class:`LidarConfig`) or ``lidar_noise_std`` (m),
    ``imu`` (:class:`ImuConfig`, ``ImuConfig.ideal()`` for none), ``encoder_ticks`` (per rev,
    4096), ``camera_config`` (:class:`CameraConfig`), ``lidar_threads`` (Embree threads, 1),
    ``render_mode`` (``"rgb_array"``: a chase view), ``profile`` (``"realistic"``, the default,
    ``"ideal"`` or a :class:`~slamgym.realism.Realism`), ``variation`` (``"seeded"``, the
    default, ``"none"`` or a :class:`~slamgym.envs.variation.Variation`), and the scenario
    conditions below.

    **Scenario conditions** (:mod:`slamgym.envs.conditions`; ``None``, the default, and the
    scenario's own value leave it bit for bit as registered; ``env.unwrapped.conditions`` holds
    those that changed it):

    =====================  =========================================  ===========  ========
    keyword                what, scenario (its own value)             range        unit
    =====================  =========================================  ===========  ========
    ``pedestrians``        people walking, Dynamic (3)                0 … 8 (int)  people
    ``pedestrian_speed``   every walker's speed, Dynamic (0.8)        0.1 … 2.5    m/s
    ``zone_friction``      the slippery zone's sliding friction        0.01 … 1.5   –
                           coefficient, SlipperyZone (0.08)
    ``ramp_angle``         the ramp's slopes, Ramp15 (15), Ramp30 (30)  5 … 40       deg
    ``corridor_length``    the mirrored walls' length,                 5 … 30       m
                           SymmetricCorridor (25)
    =====================  =========================================  ===========  ========

    A ramp of another angle keeps its deck (0.55 m high, 3 m long) and moves its feet; Ramp15's
    lap drives straight over it (where the robot cannot climb it pushes until truncated),
    Ramp30's lap attempts it and takes the detour when it fails, drives on down the far slope
    when it makes it. Walkers beyond three walk the loops of ``dynamic.MORE_PEDESTRIANS``. The
    seeded variation scales the walking speed as it does the scenario's. A value of the wrong
    type, out of range or for a scenario without that thing raises ``ValueError`` naming it.

    **Realism**: with the realistic profile every episode drives another unit of the robot:
    its VLP-16's per-laser origin heights (corrected by the driver, as a real one does) and
    calibration residuals, its tyres' loaded radii and contact positions, its IMU's scale
    factors and misalignment are drawn from the episode's seed (``env.unwrapped.unit``), and
    the LiDAR's echoes lose strength with incidence and reflectivity (dropped when weak), mix
    at depth edges and come in 2 mm steps; the hall's floor is uneven within DIN 18202 (row 3),
    so the robot rolls and pitches as it drives (``docs/realism.md``). ``"ideal"`` keeps the
    nominal robot, the flat floor and the plain Gaussian range noise: the simulation as it was
    before the realism model, bit for bit.

    **Variation**: with ``variation="seeded"`` every seed is another run of the scenario, as a
    rerun of the real experiment would be (``env.unwrapped.episode_draws``; the bands' sources
    are in :mod:`slamgym.envs.variation`), each value uniform in its band:

    ====================  =================================================  ========
    what                  band                                               unit
    ====================  =================================================  ========
    start position        0 … 0.3 along the route's first segment, ±0.2      m
                          across it
    start heading         ±3 about the first segment's                       deg
    cruise speed          0.975 … 1.025 × the scenario's (0.8)               m/s
    acceleration          0.8 … 1.2 × 1.0                                    m/s²
    angular acceleration  0.8 … 1.2 × 2.0                                    rad/s²
    walking speed         0.93 … 1.07 × the scenario's (0.8), per walker     m/s
    walker's start        anywhere on its loop, per walker                   m
    ====================  =================================================  ========

    The driver's values are ``env.unwrapped.drive_params``, which the
    :class:`~slamgym.agents.RouteFollower` reads. The robot unit (``profile``) and the sensor
    noise come from the seed either way; the variation's draws do not shift them. ``"none"``
    is the fixed run (the route start, the nominal driver and walks), bit for bit the episodes
    from before variation existed. A ``Variation`` sets other bands (along <= 1 m, across <=
    0.5 m, heading <= 10°, scales within 0.5 … 1.5); a value outside raises ``ValueError``
    naming it.

    **Reset options**: ``start_pose`` = (x m, y m, yaw rad) starts the robot there instead of on
    ``route[0]`` facing ``route[1]`` (moved by the start offset drawn by the variation).

    **Version history**: v0, first release; the realism profile (default ``"realistic"``); the
    seeded variation (default ``"seeded"``; ``"none"`` is the run before it); the scenario
    conditions (defaults: the scenarios as they were).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        scenario: str = "Static",
        laps: float = 2.0,
        camera: bool = False,
        lidar: LidarConfig | None = None,
        lidar_noise_std: float | None = None,
        imu: ImuConfig | None = None,
        encoder_ticks: int = 4096,
        camera_config: CameraConfig | None = None,
        lidar_threads: int = 1,
        render_mode: str | None = None,
        profile: str | Realism = "realistic",
        variation: str | Variation = "seeded",
        pedestrians: int | None = None,
        pedestrian_speed: float | None = None,
        zone_friction: float | None = None,
        ramp_angle: float | None = None,
        corridor_length: float | None = None,
    ) -> None:
        get_scenario(scenario)  # an unknown name fails before anything is built
        if not (isinstance(laps, int | float) and math.isfinite(laps) and laps > 0):
            raise ValueError(f"laps = {laps!r}; expected a positive number (fractions allowed)")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode = {render_mode!r}; expected None or 'rgb_array'")
        self.realism = realism_profile(profile)
        self.variation = variation_profile(variation)
        self.laps = float(laps)
        self.render_mode = render_mode
        conditions = {
            "pedestrians": pedestrians, "pedestrian_speed": pedestrian_speed,
            "zone_friction": zone_friction, "ramp_angle": ramp_angle,
            "corridor_length": corridor_length,
        }  # fmt: skip
        self.sim = HallSim(scenario, floor=self.realism.floor, conditions=conditions)
        self.spec_data = self.sim.scenario
        self.conditions = dict(self.sim.conditions)
        lidar_cfg = lidar or LidarConfig()
        if lidar_noise_std is not None:
            lidar_cfg = LidarConfig(**{**lidar_cfg.__dict__, "range_noise_std": lidar_noise_std})
        self.sensors = SensorRig(
            self.sim,
            lidar_cfg,
            imu or ImuConfig(),
            encoder_ticks,
            (camera_config or CameraConfig()) if camera else None,
            lidar_threads,
            intensity=self.realism.lidar.echo,
        )
        self.sensors.set_driver_offsets(self.realism)  # lidar_points before the first reset
        self.route = self.spec_data.route
        self.max_steps = episode_steps(self.spec_data.name, self.laps)

        self.action_space = spaces.Box(
            low=np.array([-C.MAX_LINEAR_SPEED, -C.MAX_ANGULAR_SPEED], dtype=np.float32),
            high=np.array([C.MAX_LINEAR_SPEED, C.MAX_ANGULAR_SPEED], dtype=np.float32),
            dtype=np.float32,
        )
        obs = {
            "lidar": spaces.Box(
                0.0, lidar_cfg.max_range, (C.LIDAR_RINGS, C.LIDAR_COLUMNS), np.float32
            ),
            "imu": spaces.Box(-np.inf, np.inf, (C.SUBSTEPS, 10), np.float32),
            "wheels": spaces.Box(-np.inf, np.inf, (2,), np.float64),
        }
        if self.sensors.intensity:
            obs["lidar_intensity"] = spaces.Box(0, 255, (C.LIDAR_RINGS, C.LIDAR_COLUMNS), np.uint8)
        if camera:
            cc = self.camera.config
            obs["camera"] = spaces.Box(0, 255, (cc.height, cc.width, 3), np.uint8)
        self.observation_space = spaces.Dict(obs)
        self._tracker: RouteTracker | None = None
        self.unit = None
        self.drive_params = DriveParams.nominal(self.spec_data.cruise_speed)
        self.episode_draws = None

    # --- what users and front-ends read -------------------------------------------------------
    model = property(lambda self: self.sim.model, doc="the MuJoCo model (HallSim's)")
    data = property(lambda self: self.sim.data, doc="the MuJoCo data (HallSim's)")
    extrinsics = property(
        lambda self: self.sim.extrinsics, doc='{"lidar", "imu", "camera"} -> 4x4 base_link<-sensor'
    )
    lidar = property(lambda self: self.sensors.lidar, doc="the VLP-16 (:class:`Vlp16`)")
    imu = property(lambda self: self.sensors.imu, doc="the IMU (:class:`Imu`)")
    encoders = property(lambda self: self.sensors.encoders, doc="the wheel encoders")
    camera = property(lambda self: self.sensors.camera, doc="the camera, or None")
    pedestrians = property(lambda self: self.sim.pedestrians, doc="the walking people")

    @property
    def substep_poses(self) -> np.ndarray:
        """(21, 4, 4) world<-base_link at the start of the last step and after each substep
        (a copy); the spinning scan interpolates between these."""
        return self.sensors.substep_poses

    def lidar_points(self, ranges: np.ndarray):
        """``(points (M,3) lidar frame, times (M,) s since scan start, rings (M,))``."""
        return self.sensors.lidar_points(ranges)

    def lidar_intensity(self, ranges: np.ndarray) -> np.ndarray:
        return self.lidar.intensity(ranges)

    # --- Gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        draws = draw_episode(
            self.variation, self.spec_data.cruise_speed, self.pedestrians.nominal_walks,
            self.np_random,
        )  # fmt: skip
        self.episode_draws, self.drive_params = draws, draws.drive
        x, y, yaw = start_pose(self.route, draws.start_offset)
        if options and options.get("start_pose") is not None:
            x, y, yaw = parse_start_pose(options["start_pose"])
        start = np.array([x, y])
        self.pedestrians.set_walks(draws.walker_phase_m, draws.walker_speed)
        self.unit = None  # the ideal profile draws nothing: its runs are the nominal robot's
        if not self.realism.is_ideal:
            self.unit = draw_unit(self.realism, unit_rng(self.np_random))
            self.sim.set_tyres(self.unit.wheel_radius_m, self.unit.contact_offset_m)
        self.sensors.set_unit(self.realism, self.unit)
        self.sim.reset(start[0], start[1], yaw)
        spec = self.spec_data
        self._tracker = RouteTracker(self.route, spec.attempts, self.laps, detours=spec.detours)
        self._steps = 0
        self._progress = self._tracker.progress_m(start)
        obs, frames = self.sensors.reset(self.np_random)
        return obs, self._info(None, frames, None)

    def step(self, action):
        if self._tracker is None:
            raise RuntimeError("SlamEnv.step() called before reset(); call env.reset() first")
        act = np.array(action_pair(action, "2 finite numbers (v m/s, omega rad/s)"))
        v, w = np.clip(act, self.action_space.low, self.action_space.high)
        self.sim.set_cmd_vel(v, w)
        t0 = self.sim.data.time
        wheel0 = self.sim.wheel_angles()
        obs, frames, poses = self.sensors.step(self.np_random)
        self._steps += 1
        T = poses[-1]
        slip = self._slip(poses[0], T, self.sim.wheel_angles() - wheel0)
        info = self._info(t0, frames, slip)
        self._tracker.update(T[:2, 3])
        progress = self._tracker.progress_m(T[:2, 3])
        reward = progress - self._progress
        self._progress = progress
        info["laps_completed"] = self._tracker.laps_completed
        info["route_progress_m"] = progress
        tipped = tipped_over(T)
        info["diagnostics"]["tipped_over"] = tipped
        terminated = self._tracker.done or tipped
        truncated = self._steps >= self.max_steps and not terminated
        return obs, float(reward), bool(terminated), bool(truncated), info

    def _info(self, t0, frames, slip) -> dict:
        d = self.sim.data
        T = self.sim.base_pose()
        linear, angular = self.sim.twist(T)
        start = d.time - C.LIDAR_PERIOD if t0 is None else t0
        info = {
            "time": float(d.time),
            "ground_truth": {"pose": T, "linear_velocity": linear, "angular_velocity": angular},
            "imu_time": start + C.PHYSICS_TIMESTEP * np.arange(C.SUBSTEPS),
            "diagnostics": slip
            or {
                "wheel_slip": np.zeros(2),
                "wheel_travel_m": np.zeros(2),
                "ground_travel_m": np.zeros(2),
                "tipped_over": False,
            },
            "laps_completed": 0.0,
            "route_progress_m": 0.0,
        }
        if self.camera is not None:
            info["camera_frames"] = frames
        return info

    def _slip(self, T0: np.ndarray, T1: np.ndarray, dtheta: np.ndarray) -> dict:
        """Longitudinal slip of each driven wheel over the step.

        ``(wheel travel - ground travel) / max(|wheel|, |ground|, 0.01 m)``: +1 a wheel spinning
        in place, -1 a locked wheel sliding; the 0.01 m floor (0.1 m/s) keeps near-standstill
        steps from turning millimetres of contact creep into large ratios.
        """
        wheel_travel = C.WHEEL_RADIUS * dtheta
        offsets = self.sim.wheel_offsets
        c0 = T0[:3, :3] @ offsets.T + T0[:3, 3:4]
        c1 = T1[:3, :3] @ offsets.T + T1[:3, 3:4]
        forward = 0.5 * (T0[:3, 0] + T1[:3, 0])
        ground_travel = forward @ (c1 - c0)
        denom = np.maximum(np.maximum(np.abs(wheel_travel), np.abs(ground_travel)), 0.01)
        ratio = (wheel_travel - ground_travel) / denom
        return {
            "wheel_slip": ratio,
            "wheel_travel_m": wheel_travel,
            "ground_travel_m": ground_travel,
            "tipped_over": False,
        }

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return self.sim.render_chase()

    def close(self) -> None:
        self.sensors.close()
        self.sim.close()
