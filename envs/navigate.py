"""NavigateEnv: drive the SlamEnv robot to goals drawn in the free space of a scenario's hall."""

from __future__ import annotations

import math

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from slamgym import constants as C
from slamgym.envs.free_space import FreeSpace, scenario_free_space
from slamgym.envs.navigate_loops import (
    anyone_within,
    floor_params,
    lidar_rays,
    merge_hits,
    people_rays,
    pose_matrix,
    pushing,
    reduce_scan,
)
from slamgym.envs.slam_env import SlamEnv, parse_start_pose, wheel_commands
from slamgym.sensors.raycast import StaticScene, ray_visible

#: the VLP-16 rings cast for the scan (deg): the four lowest-looking of the sensor's 16; the
#: upper rings only see what is taller than the sensor (0.96 m), which the lower ones see too
SCAN_RINGS_DEG = (-15.0, -11.0, -7.0, -3.0)
#: metres of clearance added to the robot's bounding radius when drawing starts and goals
SPAWN_MARGIN = 0.15
#: a contact whose normal is closer than this to vertical is support (floor, ramp), not a hit
SUPPORT_NORMAL_Z = math.cos(math.radians(45.0))
#: roll or pitch beyond this (rad) is tipped over
TIP_ANGLE = math.radians(60.0)
#: metres added to the pedestrians' bounds when choosing the scan columns to cast at them (float
#: slack: a wider bound only casts more rays, never changes a distance)
CULL_SLACK = 1e-6
#: metres beyond ``scan_range`` from which people are not cast at: anything they hide lies
#: beyond the range too, and a return of theirs would need a noise draw of 1 m (50 σ) to come
#: back within it
FAR_MARGIN = 1.0
#: world heights (m) of the returns the scan keeps: above the floor, below what the robot
#: passes under (float32, as numpy compared the float32 heights with these)
BAND_Z = (np.float32(0.05), np.float32(1.3))
FLOAT_TYPES = (np.dtype(np.float32), np.dtype(np.float64))


class NavigateEnv(gym.Env):
    """Point-goal navigation in the iiLab-like hall with the SlamEnv robot and physics.

    Each episode starts the robot at a random pose in free space and draws a goal in free space
    ``goal_distance`` metres away (straight line); the robot must drive there without touching
    anything. Physics is exactly :class:`~slamgym.envs.slam_env.SlamEnv`'s (same scene, robot,
    motors, 5 ms timestep, 20 substeps per 0.1 s step); what is lighter is the sensing: no IMU, no
    camera, and instead of the 28,800-ray spinning VLP-16 scan a 360-beam laser scan cast at the
    end of each step (see *Speed* below). ``env.unwrapped.sim`` is the underlying SlamEnv.

    **Action** ``Box(2,) float32`` in [-1, 1], scaled to ``cmd_vel`` and clipped:

    ====  ==========================  ==============================  =====
    idx   meaning                     maps to                         unit
    ====  ==========================  ==============================  =====
    0     linear velocity             ``a0 * max_linear_speed`` (1.0)  m/s
    1     angular velocity            ``a1 * max_angular_speed`` (1.5) rad/s
    ====  ==========================  ==============================  =====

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

    **Speed** (``benchmarks/bench_navigate.py``, one core, random actions): ~1,050-1,150
    steps/s on the project's machine when it is not loaded by other jobs (8-9x a SlamEnv step
    in the same run; Dynamic's people cost ~5 % of a step). The 20 physics substeps cost
    ~0.27 ms per step at rest and ~0.55 ms while the robot follows random commands (the solver
    iterates more while it accelerates): about 60 % of a step, not reduced (fewer substeps or
    a longer timestep would change the robot's dynamics, which SlamEnv's 5 ms step was
    validated with). The 4 × 360 = 1,440-ray Embree cast costs ~0.15-0.2 ms (1/20 of the full
    scan); the scan is cast at the step's end pose (no motion distortion, unlike SlamEnv's
    spinning scan). The floor is not in that Embree scene: it is met analytically (its
    returns, lower than 5 cm, are all dropped, so only what it hides matters, and that is the
    same). The world rays, the per-ray work after the cast (floor, noise, limits, nearest per
    column) and the pedestrian cull are compiled loops (``slamgym.envs.navigate_loops``,
    numba), tested to give numpy's float32 results bit for bit. In Dynamic the pedestrians,
    which are kinematic and collide with nothing, are placed once per step at its end time,
    before the physics (so its kinematics puts them where the scan and the collision test see
    them), and cast with MuJoCo's ray functions only on the 1° columns their bounds reach and
    only when within ``scan_range`` + 1 m (a conservative cull: the scan is the same as
    casting every ray at them).

    **Reset options**: ``start_pose`` (x m, y m, yaw rad) and ``goal`` (x m, y m) replace the
    drawn ones (world frame; not checked against free space).

    **Arguments**: ``scenario`` ("Static", ...), ``goal_distance`` ((min, max) m, (2, 8)),
    ``goal_tolerance`` (m, 0.5), ``max_steps`` (300), ``max_linear_speed`` (m/s, 1.0, at most
    1.5), ``max_angular_speed`` (rad/s, 1.5, at most 1.5), ``scan_range`` (m, 10),
    ``scan_rings_deg`` (VLP-16 ring elevations), ``scan_noise_std`` (m, the LiDAR's 0.02 when
    None), ``pose_source`` ("ground_truth" | "slam"),
    ``frontend`` (registry name, "wheel"), ``progress_weight``, ``time_penalty``,
    ``goal_reward``, ``collision_penalty``.

    **Version history**: v0, first release.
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
    ) -> None:
        lo, hi = _pair(goal_distance, "goal_distance")
        _positive(goal_tolerance, "goal_tolerance")
        _positive(scan_range, "scan_range")
        if not (isinstance(max_steps, int) and max_steps >= 1):
            raise ValueError(f"max_steps = {max_steps!r}; expected an integer >= 1")
        if not 0 < max_linear_speed <= C.MAX_LINEAR_SPEED:
            raise ValueError(
                f"max_linear_speed = {max_linear_speed!r}; expected (0, {C.MAX_LINEAR_SPEED}] m/s"
            )
        if not 0 < max_angular_speed <= C.MAX_ANGULAR_SPEED:
            raise ValueError(
                f"max_angular_speed = {max_angular_speed!r}; expected (0, "
                f"{C.MAX_ANGULAR_SPEED}] rad/s"
            )
        if pose_source not in ("ground_truth", "slam"):
            raise ValueError(f"pose_source = {pose_source!r}; expected 'ground_truth' or 'slam'")
        self.sim = SlamEnv(scenario=scenario, camera=False, render_mode=render_mode)
        self.render_mode = render_mode
        self.goal_distance = (lo, hi)
        self.goal_tolerance = float(goal_tolerance)
        self.max_steps = max_steps
        self.speed_scale = np.array([max_linear_speed, max_angular_speed])
        self._speed = (float(max_linear_speed), float(max_angular_speed))
        self._motor_l, self._motor_r = (int(i) for i in self.sim._motors)
        self._wheel_q = tuple(int(i) for i in self.sim._wheel_qpos)
        self.scan_range = float(scan_range)
        self.pose_source = pose_source
        self.weights = (progress_weight, time_penalty, goal_reward, collision_penalty)
        self.frontend = None
        self._full_sensing = False
        if pose_source == "slam":
            from slamgym.evaluation.frontends import FrontendSpec, make_frontend

            self.frontend = make_frontend(frontend)
            self._frontend_spec = FrontendSpec.from_env(self.sim)
            self._full_sensing = frontend != "wheel"

        # The light step reads no MuJoCo sensor (the IMU is SlamEnv's), so it skips their
        # computation (the accelerometer's extra dynamics pass), and it skips the constraint
        # islands' bookkeeping (one robot: one island); the physics is the same bit for bit
        # (tested). SlamEnv's own reset and step keep both.
        m = self.sim.model
        self._flags_sensing = int(m.opt.disableflags)
        self._flags_light = self._flags_sensing | (
            0
            if self._full_sensing
            else int(mujoco.mjtDisableBit.mjDSBL_SENSOR | mujoco.mjtDisableBit.mjDSBL_ISLAND)
        )
        if scan_noise_std is not None and not (
            isinstance(scan_noise_std, int | float) and scan_noise_std >= 0
        ):
            raise ValueError(f"scan_noise_std = {scan_noise_std!r}; expected a number >= 0 (m)")
        self._scan_noise = scan_noise_std
        self._robot_footprint()
        self.free_space: FreeSpace = scenario_free_space(
            self.sim.spec_data.scene, round(self.robot_radius + SPAWN_MARGIN, 3)
        )
        self._free_cells = self.free_space.cell_centres()
        self._scan_setup(tuple(float(e) for e in scan_rings_deg))
        # contact classification tables, by geom id
        self._is_robot = m.geom_group == C.GROUP_ROBOT_COLLISION
        self._is_static = m.geom_group == C.GROUP_STATIC
        self._peds = bool(len(self.sim._ped_mocap))
        if self._peds:
            self._ped_radius = float(
                max(
                    m.geom_size[g, 0]
                    for g in range(m.ngeom)
                    if m.geom_group[g] == C.GROUP_DYNAMIC
                    and m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE
                )
            )
            # squared reach of a person's centre that can touch the robot (with float slack)
            self._ped_reach2 = (self.robot_radius + self._ped_radius + CULL_SLACK) ** 2

        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        low = np.concatenate([np.zeros(360), [0.0, -1.0, -1.0, -np.inf, -np.inf]])
        high = np.concatenate([np.ones(360), [np.inf, 1.0, 1.0, np.inf, np.inf]])
        self.observation_space = spaces.Box(low.astype(np.float32), high.astype(np.float32))
        self.goal = np.zeros(2)
        self._steps = 0
        self._mat = np.zeros(9)

    # --- set-up ---------------------------------------------------------------------------------
    def _robot_footprint(self) -> None:
        """Collision boxes (base_link frame) and the robot's bounding circle on the floor."""
        m, base = self.sim.model, self.sim._base
        boxes, corners = [], []
        for g in np.flatnonzero(m.geom_group == C.GROUP_ROBOT_COLLISION):
            b = m.geom_bodyid[g]
            if b != base and m.body_parentid[b] != base:
                raise ValueError(f"robot collision geom {g} is not on base_link or its children")
            centre = m.geom_pos[g, :2] + (m.body_pos[b, :2] if b != base else 0.0)
            if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
                half = m.geom_size[g, :2]
                boxes.append((centre, half))
            else:
                half = np.full(2, m.geom_size[g, 0])  # spheres: their bounding square
            corners.append(centre + half * [[-1, -1], [-1, 1], [1, -1], [1, 1]])
        pts = np.concatenate(corners)
        self.robot_centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))  # in base_link, m
        self.robot_radius = float(np.linalg.norm(pts - self.robot_centre, axis=1).max())
        self._robot_centre = self.robot_centre.tolist()
        self._boxes = boxes
        self._box_centre = np.array([c for c, _ in boxes]).reshape(-1, 1, 2)  # (B, 1, 2)
        self._box_half = np.array([h for _, h in boxes]).reshape(-1, 1, 2)

    def _scan_setup(self, rings: tuple[float, ...]) -> None:
        if not rings or any(not -15.0 <= e <= 15.0 for e in rings):
            raise ValueError(f"scan_rings_deg = {rings!r}; expected VLP-16 elevations in ±15°")
        el = np.radians(np.asarray(rings))[:, None]
        az = np.radians(np.arange(360.0))[None, :]
        dirs = np.stack(
            [np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el) * np.ones_like(az)], -1
        )
        self._dirs_lidar = dirs.reshape(-1, 3)  # (R*360, 3) in the lidar frame
        self._n_rings = len(rings)
        self._extrinsics = np.ascontiguousarray(self.sim.extrinsics["lidar"])
        self._rays64 = np.empty((len(self._dirs_lidar), 6))
        self._rays = np.empty((len(self._dirs_lidar), 6), dtype=np.float32)
        self._noise_draw = np.empty(len(self._dirs_lidar))
        self._cull_cols = np.zeros((len(rings), 360), dtype=bool)  # rays to cast at people
        self._people_bounds()
        cfg = self.sim.lidar.config
        noise = cfg.range_noise_std if self._scan_noise is None else self._scan_noise
        # float32 limits: numpy compared the float32 ranges with Python floats in float32
        self._range_limits = (np.float32(cfg.min_range), np.float32(cfg.max_range), noise)
        self._range32 = np.float32(self.scan_range)
        # The floor is met analytically, the rest of the static world in an Embree scene of
        # its own (the floor's two big triangles make every ray's traversal ~30 % dearer).
        # Its returns are all dropped (lower than 5 cm), so only what it hides matters, and
        # that is the same: see reduce_scan.
        m, d = self.sim.model, self.sim.data
        planes = np.flatnonzero(
            (m.geom_group == C.GROUP_STATIC)
            & (m.geom_type == mujoco.mjtGeom.mjGEOM_PLANE)
            & ray_visible(m)
        )
        level = len(planes) == 1 and d.geom_xmat[planes[0], 8] == 1.0
        floor = int(planes[0]) if level else None
        self._floor = floor_params(m, d, floor)
        self._static = StaticScene(m, d, exclude=() if floor is None else (floor,))
        self._scan_out = np.empty(360, dtype=np.float32)
        # buffers of the rays cast at the people: directions, mj_multiRay's geom ids, distances
        self._ped_dirs = np.empty((len(self._dirs_lidar), 3))
        self._ped_index = np.empty(len(self._dirs_lidar), dtype=np.intp)
        self._ped_geomid = np.empty(len(self._dirs_lidar), dtype=np.int32)
        self._ped_dist = np.empty(len(self._dirs_lidar))

    def _people_bounds(self) -> None:
        """One swept sphere per moving body, along its z axis, holding all its visible geoms.

        Each geom is bounded as :meth:`DynamicCaster.segment_ends` does (a segment and a
        radius r, in its body's frame); a point of the segment lies at a height in [lo, hi]
        along the body's z axis and within the farther end's offset from that axis, so the
        body's segment (0, 0, lo)-(0, 0, hi) with radius max(offset + r) holds the geom. For
        a person (torso capsule and head sphere on one vertical axis) that is as tight as the
        capsule: one cull test per person instead of one per geom.
        """
        m, caster = self.sim.model, self.sim.lidar.dynamic
        bounds: dict[int, tuple[float, float, float]] = {}
        mat = np.empty(9)
        for g, half, r in zip(caster.geom_ids, caster.half_len, caster.radius):
            mujoco.mju_quat2Mat(mat, m.geom_quat[g])
            axis = mat.reshape(3, 3)[:, 2]
            b = int(m.geom_bodyid[g])
            lo, hi, radius = bounds.get(b, (math.inf, -math.inf, 0.0))
            for x, y, z in (m.geom_pos[g] + half * axis, m.geom_pos[g] - half * axis):
                lo, hi = min(lo, float(z)), max(hi, float(z))
                radius = max(radius, math.hypot(x, y) + float(r))
            bounds[b] = (lo, hi, radius)
        bodies = sorted(bounds)
        first = bodies[0] if bodies else 0
        self._ped_body_rows = slice(first, bodies[-1] + 1 if bodies else 0)  # xpos rows to read
        # (row in that slice, segment's lower and upper height, radius + float slack)
        self._cull_index = np.array([b - first for b in bodies], dtype=np.intp)
        self._cull_bounds = np.array(
            [(*bounds[b][:2], bounds[b][2] + CULL_SLACK) for b in bodies], dtype=float
        ).reshape(-1, 3)  # segment's lower and upper height, radius + float slack

    # --- Gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        rng = self.np_random
        start, yaw, goal = self._draw_task(rng)
        if options and options.get("start_pose") is not None:
            x, y, yaw = parse_start_pose(options["start_pose"])
            start = np.array([x, y])
        if options and options.get("goal") is not None:
            goal = np.asarray(options["goal"], dtype=float).reshape(2)
        sim_seed = int(rng.integers(2**31))
        self.sim.model.opt.disableflags = self._flags_sensing
        sim_obs, info = self.sim.reset(seed=sim_seed, options={"start_pose": (*start, yaw)})
        self.sim.model.opt.disableflags = self._flags_light
        self.goal = goal
        self._goal_xy = goal.tolist()
        self._steps = 0
        self._path = 0.0
        d = self.sim.data
        self._wheels = self.sim.encoders.read(d.qpos[self.sim._wheel_qpos]).tolist()
        self._T0 = info["ground_truth"]["pose"].copy()
        self._xy = self._T0[:2, 3].tolist()
        if self.frontend is not None:
            self.frontend.reset(self._frontend_spec)
            self._odom_base = np.asarray(self.frontend.update(sim_obs, info["time"]), float)
        self._dist = self._true_distance(*self._xy)
        obs, est = self._observe(self._T0, (0.0, 0.0))
        return obs, self._info(self._T0, est, self._dist, False, None)

    def _draw_task(self, rng: np.random.Generator):
        """A free start pose and a free goal ``goal_distance`` away, by rejection sampling.

        The start's robot centre (not base_link, which sits on the front axle) lies on a free
        cell, so the whole robot clears every obstacle; the goal is a free point drawn at a
        uniform distance and direction from the start's base_link.
        """
        cells, fs = self._free_cells, self.free_space
        res = fs.resolution
        lo, hi = self.goal_distance
        for _ in range(1000):
            centre = cells[rng.integers(len(cells))] + rng.uniform(-0.5, 0.5, 2) * res
            yaw = float(rng.uniform(-math.pi, math.pi))
            c, s = math.cos(yaw), math.sin(yaw)
            start = centre - np.array([[c, -s], [s, c]]) @ self.robot_centre
            r, a = rng.uniform(lo, hi), rng.uniform(-math.pi, math.pi)
            goal = start + r * np.array([math.cos(a), math.sin(a)])
            if fs.is_free(goal):
                return start, yaw, goal
        raise RuntimeError(
            f"no free goal {lo}-{hi} m from 1000 random starts in {self.sim.spec_data.name}; "
            "check goal_distance"
        )

    def step(self, action):
        if not hasattr(self, "_path"):
            raise RuntimeError("NavigateEnv.step() called before reset(); call env.reset() first")
        if type(action) is np.ndarray and action.shape == (2,) and action.dtype in FLOAT_TYPES:
            a0, a1 = action.tolist()  # the policy's float32 or float64 pair: exact floats
        else:
            a = np.asarray(action, dtype=np.float64)
            if a.shape != (2,):
                raise ValueError(f"action {a.tolist()}; expected 2 finite numbers in [-1, 1]")
            a0, a1 = float(a[0]), float(a[1])
        if not (math.isfinite(a0) and math.isfinite(a1)):
            a = np.asarray(action, dtype=np.float64)
            raise ValueError(f"action {a.tolist()}; expected 2 finite numbers in [-1, 1]")
        # plain floats: the same IEEE clip and products as numpy's on the (2,) array, cheaper
        v = min(max(a0, -1.0), 1.0) * self._speed[0]
        w = min(max(a1, -1.0), 1.0) * self._speed[1]
        sim = self.sim
        d = sim.data
        if self._full_sensing:
            sim_obs = sim.step(np.array([v, w], dtype=np.float32))[0]
            wheels = sim_obs["wheels"].tolist()
        else:
            m = sim.model
            d.ctrl[self._motor_l], d.ctrl[self._motor_r] = wheel_commands(v, w)
            if self._peds:
                # People are kinematic and touch nothing (contype 0), so only where they are
                # when the scan is cast and the collision test runs, the step's end, matters:
                # placed there now, the substeps' kinematics put their geoms there too.
                end, dt = d.time, m.opt.timestep
                for _ in range(C.SUBSTEPS):
                    end += dt  # the float mj_step's clock will reach
                sim._place_pedestrians(end)
            mujoco.mj_step(m, d, nstep=C.SUBSTEPS)
            sim._physics()
            qpos = d.qpos
            wheels = sim.encoders.read_pair(
                qpos.item(self._wheel_q[0]), qpos.item(self._wheel_q[1])
            )
            sim_obs = {"wheels": np.array(wheels)} if self.frontend is not None else None
        self._steps += 1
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
            self._odom_base = np.asarray(self.frontend.update(sim_obs, float(d.time)), float)
        obs, est = self._observe(T, vel)

        dist = self._true_distance(x, y)
        w_prog, w_time, r_goal, r_coll = self.weights
        reward = w_prog * (self._dist - dist) - w_time
        self._dist = dist
        hit = self._collision(T)
        # roll and pitch as slamgym.transforms.rpy_from_mat (ZYX) computes them
        pitch = math.asin(min(max(-T[2, 0], -1.0), 1.0))
        roll = math.atan2(T[2, 1], T[2, 2])
        tipped = max(abs(roll), abs(pitch)) > TIP_ANGLE
        success = dist <= self.goal_tolerance and hit is None
        if success:
            reward += r_goal
        if hit is not None:
            reward -= r_coll
        terminated = success or hit is not None or tipped
        truncated = self._steps >= self.max_steps and not terminated
        info = self._info(T, est, dist, success, hit)
        info["tipped_over"] = tipped
        return obs, float(reward), bool(terminated), bool(truncated), info

    # --- pieces -----------------------------------------------------------------------------
    def _pose(self) -> np.ndarray:
        """world<-base_link now (4x4), from the free joint (MuJoCo's quaternion to matrix)."""
        q = self.sim._free_qpos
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
        obs[:360] = self._scan(T)
        obs[360] = dist / self.scan_range
        obs[361] = math.cos(bearing)
        obs[362] = math.sin(bearing)
        obs[363] = vel[0] / self._speed[0]
        obs[364] = vel[1] / self._speed[1]
        return obs, est

    def _scan(self, T: np.ndarray) -> np.ndarray:
        """(360,) nearest horizontal return per degree over the scan rings, / scan_range
        (float32; a buffer the next call overwrites)."""
        sim = self.sim
        rays64 = self._rays64
        T_lidar = lidar_rays(T, self._extrinsics, self._dirs_lidar, rays64, self._rays)
        origin = rays64[0, :3]  # contiguous, as mj_multiRay wants it
        dirs = rays64[:, 3:]
        t = self._static.cast_rays(self._rays)
        if self._peds:
            rays, at = self._people_rays(origin, T_lidar[:3, :3], dirs)
            if len(rays):
                n = len(rays)
                geomid, dist = self._ped_geomid[:n], self._ped_dist[:n]
                sim.lidar.dynamic.cast_into(sim.data, origin, at, 2 * self.scan_range, geomid, dist)
                merge_hits(t, rays, geomid, dist)
        r_min, r_max, noise = self._range_limits
        if noise > 0:  # normal(0, noise) is noise * standard_normal: the same draws and values
            self.np_random.standard_normal(out=self._noise_draw)
        out = self._scan_out
        reduce_scan(
            t, self._rays, self._noise_draw, noise, r_min, r_max, *BAND_Z, self._range32,
            self._n_rings, self._floor, out,
        )  # fmt: skip
        return out

    def _people_rays(self, origin: np.ndarray, R: np.ndarray, dirs: np.ndarray):
        """The scan rays that can hit a pedestrian (conservative): (indices (N,) sorted, their
        world directions (N, 3) from ``dirs``), views of buffers reused by the next call.

        ``origin`` (3,) and ``R`` (3,3) are the lidar's world pose; the people are read where
        ``sim.data`` has them. Each moving body is bounded by a swept sphere along its z axis
        (:meth:`_people_bounds`, radius r). A ray that hits it passes, seen from above in the
        lidar frame, within r of the axis' projection, so its azimuth lies within asin(r / d)
        of the projection's azimuth span (d: the projection's distance to the origin; every
        azimuth when d <= r). Only the 1° columns in those spans are cast: every other ray
        misses every pedestrian. People farther than ``scan_range + FAR_MARGIN`` (horizontally,
        where the scan measures) are not cast at: what they hide is out of range too. So the
        scan is the same as casting all rays. The loop is compiled: :func:`people_rays`.
        """
        d, rows = self.sim.data, self._ped_body_rows
        n = people_rays(
            d.xpos[rows], d.xmat[rows], self._cull_index, self._cull_bounds, origin, R,
            self.scan_range + FAR_MARGIN, CULL_SLACK, self._cull_cols, dirs, self._ped_index,
            self._ped_dirs,
        )  # fmt: skip
        return self._ped_index[:n], self._ped_dirs[:n]

    def _collision(self, T: np.ndarray) -> str | None:
        """Name of what the robot is pushing against (see Episode end), or None."""
        d, m = self.sim.data, self.sim.model
        if d.ncon:
            contact = d.contact
            other = pushing(
                contact.geom, contact.frame, self._is_robot, self._is_static, SUPPORT_NORMAL_Z
            )
            if other >= 0:
                return mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, other) or f"geom{other}"
        if self._peds:
            if self._full_sensing:  # SlamEnv placed them at its last substep's start
                xy, _ = self.sim.pedestrians.poses(float(d.time))
                pos, rows = xy, np.arange(len(xy))
            else:  # placed at the step's end time by step()
                xy, pos, rows = None, d.mocap_pos, self.sim._ped_mocap_ids
            # nobody within the robot's bounding circle + a person's radius: nobody touches a box
            (r00, r01, _, x), (r10, r11, _, y) = T[:2].tolist()
            bx, by = self._robot_centre
            cx, cy = r00 * bx + r01 * by + x, r10 * bx + r11 * by + y
            if not anyone_within(pos, rows, cx, cy, self._ped_reach2):
                return None
            if xy is None:
                xy = d.mocap_pos[rows, :2]
            local = (xy - T[:2, 3]) @ T[:2, :2]  # people in base_link
            gap = np.maximum(np.abs(local - self._box_centre) - self._box_half, 0.0)  # (B, P, 2)
            close = np.hypot(gap[..., 0], gap[..., 1]) < self._ped_radius
            if close.any():
                box = int(np.flatnonzero(close.any(axis=1))[0])  # the first box, as a loop would
                return f"{C.PEDESTRIAN_PREFIX}{int(np.flatnonzero(close[box])[0])}"
        return None

    def _info(self, T, est, dist, success, hit) -> dict:
        d = self.sim.data
        dq = self.sim._free_qvel
        return {
            "time": float(d.time),
            "ground_truth": {
                "pose": T,
                "linear_velocity": d.qvel[dq : dq + 3].copy(),
                "angular_velocity": T[:3, :3] @ d.qvel[dq + 3 : dq + 6],
            },
            "goal": self.goal.copy(),
            "goal_distance_m": dist,
            "is_success": bool(success),
            "collision": hit is not None,
            "collision_with": hit,
            "path_length_m": self._path,
            "pose_estimate": est,
        }

    def render(self):
        return self.sim.render()

    def close(self) -> None:
        self.sim.close()


def _pair(value, name: str) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}; expected (min m, max m)") from None
    if not (0 < lo <= hi and math.isfinite(hi)):
        raise ValueError(f"{name} = {value!r}; expected 0 < min <= max (m)")
    return lo, hi


def _positive(value, name: str) -> None:
    if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
        raise ValueError(f"{name} = {value!r}; expected a positive number")
