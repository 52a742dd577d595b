"""HallSim: the physics of one scenario, shared by every task (dm_control's Physics half).

A HallSim owns the MuJoCo model and data of a scenario's scene, the robot's names and ids, the
sensors' mounting (extrinsics), the differential-drive controller (cmd_vel -> wheel speeds), the
walking pedestrians, and stepping with the physics check. It knows nothing of routes, goals,
rewards or sensors' noise: :class:`~slamgym.envs.slam_env.SlamEnv` and
:class:`~slamgym.envs.navigate.NavigateEnv` are tasks on top of it.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from numba import njit

from slamgym import constants as C
from slamgym.envs.conditions import check_conditions, conditioned_spec, edits_scene
from slamgym.envs.pedestrians import Pedestrians
from slamgym.envs.scenarios import get_scenario
from slamgym.envs.scene_edits import edit_scene
from slamgym.envs.uneven_floor import uneven_floor_model
from slamgym.paths import asset_path
from slamgym.physics import PhysicsCheck, check_physics, warning_counts
from slamgym.realism import FloorRealism
from slamgym.transforms import pose, quat_to_mat, rpy_from_mat, yaw_quat

#: roll or pitch beyond this (rad) is tipped over
TIP_ANGLE = math.radians(60.0)
#: physics steps the contacts settle for at reset, before the sequence starts at t = 0
SETTLE_STEPS = 100


class HallSim:
    """Model, data and robot of one scenario (``"Static"``, ...; see :mod:`slamgym.envs.scenarios`).

    Attributes: ``scenario`` (its spec), ``model``, ``data``, ``extrinsics`` (``{"lidar",
    "imu", "camera"}`` -> 4x4 base_link<-sensor; camera: optical frame, z forward),
    ``pedestrians``, and the ids tasks and sensors read: ``base_body``, ``free_qpos`` /
    ``free_qvel`` (the free joint's addresses), ``wheel_qpos`` (left, right), ``motors``,
    ``gyro`` / ``accel`` / ``quat`` (slices of ``data.sensordata``), ``ped_mocap_ids``,
    ``wheel_offsets`` (wheel centres in base_link), ``floor`` (the uneven floor's
    :class:`~slamgym.floor.FloorField`, or None for the scene's flat one).

    ``floor``: a :class:`~slamgym.realism.FloorRealism` that is uneven turns the scene's flat
    floor pieces into height fields of one uneven floor (:mod:`slamgym.envs.uneven_floor`).
    ``conditions``: the scenario's conditions (keyword -> value, :mod:`slamgym.envs.conditions`;
    ``conditions`` holds the checked ones that change it, ``scenario`` the spec they make).
    """

    def __init__(
        self, scenario: str, floor: FloorRealism | None = None, conditions: dict | None = None
    ) -> None:
        self.conditions = check_conditions(scenario, conditions or {})
        self.scenario = conditioned_spec(get_scenario(scenario), self.conditions)
        path = asset_path(self.scenario.scene)
        scene = path
        if edits_scene(self.conditions):
            scene = mujoco.MjSpec.from_file(str(path))
            edit_scene(scene, self.scenario, self.conditions)
        self.floor = None
        if floor is not None and floor.uneven:
            self.model, self.floor = uneven_floor_model(scene, floor)
        elif scene is path:
            self.model = mujoco.MjModel.from_xml_path(str(path))
        else:
            self.model = scene.compile()
        self.data = mujoco.MjData(self.model)
        self._check = PhysicsCheck(self.data)
        if abs(self.model.opt.timestep - C.PHYSICS_TIMESTEP) > 1e-12:
            raise ValueError(f"{self.scenario.scene}: timestep must be {C.PHYSICS_TIMESTEP} s")
        self._ids()
        self.extrinsics = self._extrinsics()
        mujoco.mj_forward(self.model, self.data)
        self.pedestrians = Pedestrians(self.scenario.pedestrians)
        if len(self.pedestrians) != len(self.ped_mocap_ids):
            raise ValueError(
                f"scenario {self.scenario.name}: {len(self.pedestrians)} pedestrian loops but "
                f"{len(self.ped_mocap_ids)} pedestrian bodies in {self.scenario.scene}"
            )
        self._chase = None

    # --- the robot's tyres ----------------------------------------------------------------------
    def set_tyres(self, radii: tuple[float, float], contact_offsets: tuple[float, float]) -> None:
        """Give the driven wheels' collision spheres these radii (m, left and right) and move
        each wheel outwards by its contact offset (m): the wheels as the floor sees them,
        which the odometry, assuming the nominal radius and base, does not know. Each axle
        moves down by its tyre's shortfall, as a sprung drive unit keeps its tyre on the floor
        (on a rigid chassis a smaller tyre would lose its load and slip)."""
        m = self.model
        for geom, body, side, r, off in zip(
            self._tyre_geoms, self._wheel_bodies, (1.0, -1.0), radii, contact_offsets
        ):
            if not (math.isfinite(r) and 0.5 * C.WHEEL_RADIUS < r < 1.5 * C.WHEEL_RADIUS):
                raise ValueError(f"tyre radius {r!r} m; expected within 50 % of {C.WHEEL_RADIUS}")
            m.geom_size[geom, 0] = r
            m.geom_rbound[geom] = r
            m.geom_aabb[geom, 3:] = r
            m.body_pos[body, 1] = side * (0.5 * C.WHEEL_BASE + off)
            m.body_pos[body, 2] = r - C.WHEEL_RADIUS

    # --- model lookups --------------------------------------------------------------------------
    def _ids(self) -> None:
        m = self.model
        name = mujoco.mj_name2id
        self.base_body = name(m, mujoco.mjtObj.mjOBJ_BODY, C.BASE_BODY)
        free = name(m, mujoco.mjtObj.mjOBJ_JOINT, C.FREE_JOINT)
        self.free_qpos, self.free_qvel = int(m.jnt_qposadr[free]), int(m.jnt_dofadr[free])
        wheels = (C.LEFT_WHEEL_JOINT, C.RIGHT_WHEEL_JOINT)
        jid = [name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in wheels]
        self.wheel_qpos = np.array([m.jnt_qposadr[j] for j in jid])
        self._wheel_bodies = np.array([m.jnt_bodyid[j] for j in jid])
        self.wheel_offsets = np.array([m.body_pos[b] for b in self._wheel_bodies])
        casters = [name(m, mujoco.mjtObj.mjOBJ_BODY, b) for b in C.CASTER_BODIES]
        self._caster_offsets = np.array([m.body_pos[b] for b in casters])
        self._tyre_geoms = [
            name(m, mujoco.mjtObj.mjOBJ_GEOM, g) for g in (C.LEFT_WHEEL_GEOM, C.RIGHT_WHEEL_GEOM)
        ]
        self.motors = np.array(
            [name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, a) for a in (C.LEFT_MOTOR, C.RIGHT_MOTOR)]
        )

        def sensor_slice(sensor: str) -> slice:
            sid = name(m, mujoco.mjtObj.mjOBJ_SENSOR, sensor)
            return slice(m.sensor_adr[sid], m.sensor_adr[sid] + m.sensor_dim[sid])

        self.gyro = sensor_slice(C.SENSOR_GYRO)
        self.accel = sensor_slice(C.SENSOR_ACCEL)
        self.quat = sensor_slice(C.SENSOR_QUAT)
        mocap = []
        while (bid := name(m, mujoco.mjtObj.mjOBJ_BODY, f"{C.PEDESTRIAN_PREFIX}{len(mocap)}")) >= 0:
            mocap.append(m.body_mocapid[bid])
        self.ped_mocap_ids = np.asarray(mocap, dtype=np.intp)

    def _extrinsics(self) -> dict[str, np.ndarray]:
        m = self.model
        out = {}
        for key, site in (("lidar", C.LIDAR_SITE), ("imu", C.IMU_SITE)):
            sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, site)
            if m.site_bodyid[sid] != self.base_body:
                raise ValueError(f"site {site!r} must be attached to {C.BASE_BODY!r}")
            out[key] = pose(quat_to_mat(m.site_quat[sid]), m.site_pos[sid])
        cid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, C.CAMERA)
        # MuJoCo cameras look along -z with y up; the optical frame looks along +z with y down.
        mj_to_optical = np.diag([1.0, -1.0, -1.0])
        out["camera"] = pose(quat_to_mat(m.cam_quat[cid]) @ mj_to_optical, m.cam_pos[cid])
        return out

    # --- stepping -------------------------------------------------------------------------------
    def reset(self, x: float, y: float, yaw: float) -> None:
        """Put the robot at rest at (x, y) facing ``yaw``, people at their t = 0 places; the
        contacts settle for ``SETTLE_STEPS`` physics steps, then the clock restarts at 0."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        q = self.free_qpos
        d.qpos[q : q + 3] = [x, y, C.WHEEL_RADIUS + self._floor_lift(x, y, yaw)]
        d.qpos[q + 3 : q + 7] = yaw_quat(yaw)
        self.place_pedestrians(0.0)
        for _ in range(SETTLE_STEPS):
            mujoco.mj_step(m, d)
        check_physics(d, np.zeros(len(warning_counts(d)), dtype=int))
        d.time = 0.0
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        self._check.rebase()

    def _floor_lift(self, x: float, y: float, yaw: float) -> float:
        """How high (m) the uneven floor rises under the robot's wheels and casters at this
        pose, so that it starts on the floor rather than in it (0 on the flat floor)."""
        if self.floor is None:
            return 0.0
        c, s = math.cos(yaw), math.sin(yaw)
        local = np.vstack([self.wheel_offsets[:, :2], self._caster_offsets[:, :2]])
        px = x + c * local[:, 0] - s * local[:, 1]
        py = y + s * local[:, 0] + c * local[:, 1]
        return float(self.floor.height_at(px, py).max())

    def set_cmd_vel(self, v: float, w: float) -> None:
        """Command the motors with base_link's linear ``v`` (m/s) and angular ``w`` (rad/s)."""
        self.data.ctrl[self.motors] = wheel_commands(v, w)

    def substep(self) -> None:
        """One 5 ms physics step, the people placed where they are at its start; raises
        :class:`~slamgym.physics.PhysicsError` if the simulation diverged."""
        if len(self.ped_mocap_ids):
            self.place_pedestrians(self.data.time)
        mujoco.mj_step(self.model, self.data)
        self._check()

    def step_to_scan_end(self) -> None:
        """All ``SUBSTEPS`` physics steps of one 0.1 s step in one call, the people placed once
        where they are at its end: they are kinematic and touch nothing (contype 0), so only
        where they stand for what is sensed at the end of the step matters."""
        m, d = self.model, self.data
        if len(self.ped_mocap_ids):
            end, dt = d.time, m.opt.timestep
            for _ in range(C.SUBSTEPS):
                end += dt  # the float clock mj_step will reach
            self.place_pedestrians(end)
        mujoco.mj_step(m, d, nstep=C.SUBSTEPS)
        self._check()

    def place_pedestrians(self, t: float) -> None:
        """Move the pedestrians' mocap bodies to their places at time ``t`` (s)."""
        if len(self.ped_mocap_ids):
            d = self.data
            self.pedestrians.place(t, d.mocap_pos, d.mocap_quat, self.ped_mocap_ids)

    # --- state ----------------------------------------------------------------------------------
    def wheel_angles(self) -> np.ndarray:
        """(left, right) wheel joint angles (rad), a copy."""
        return self.data.qpos[self.wheel_qpos]

    def base_pose(self) -> np.ndarray:
        """world<-base_link now (4x4, a new array)."""
        out = np.empty((4, 4))
        self.base_pose_into(out)
        return out

    def base_pose_into(self, out: np.ndarray) -> None:
        """Write :meth:`base_pose` into ``out`` (4x4) without a new array (the sensor rig's
        21 substep poses a step)."""
        pose_from_qpos_into(self.data.qpos, self.free_qpos, out)

    def twist(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """base_link's linear (m/s) and angular (rad/s) velocity in the world frame; ``T`` is
        its pose now."""
        dq, qvel = self.free_qvel, self.data.qvel
        return qvel[dq : dq + 3].copy(), T[:3, :3] @ qvel[dq + 3 : dq + 6]

    def render_chase(self) -> np.ndarray:
        """An RGB (480, 640, 3) view from 6 m behind and above the robot."""
        if self._chase is None:
            renderer = mujoco.Renderer(self.model, 480, 640)
            cam = mujoco.MjvCamera()
            cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
            cam.trackbodyid = self.base_body
            cam.distance, cam.elevation = 6.0, -30.0
            self._chase = (renderer, cam)
        renderer, cam = self._chase
        cam.azimuth = math.degrees(rpy_from_mat(self.base_pose()[:3, :3])[2]) + 180
        renderer.update_scene(self.data, cam)
        return renderer.render()

    def close(self) -> None:
        if self._chase is not None:
            self._chase[0].close()
            self._chase = None


def tipped_over(T: np.ndarray) -> bool:
    """Whether the pose ``T`` (4x4) has rolled or pitched beyond ``TIP_ANGLE``; roll and pitch
    as :func:`slamgym.transforms.rpy_from_mat` (ZYX) computes them."""
    pitch = math.asin(min(max(-float(T[2, 0]), -1.0), 1.0))
    roll = math.atan2(float(T[2, 1]), float(T[2, 2]))
    return max(abs(roll), abs(pitch)) > TIP_ANGLE


def wheel_commands(v: float, w: float) -> tuple[float, float]:
    """Left and right wheel speeds (rad/s) for base_link's cmd_vel ``v`` (m/s), ``w`` (rad/s)."""
    half = 0.5 * C.WHEEL_BASE * w
    return (v - half) / C.WHEEL_RADIUS, (v + half) / C.WHEEL_RADIUS


def parse_start_pose(value) -> tuple[float, float, float]:
    """A start pose option: (x m, y m, yaw rad) on the floor."""
    try:
        x, y, yaw = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"start_pose = {value!r}; expected (x m, y m, yaw rad)") from None
    if not all(math.isfinite(v) for v in (x, y, yaw)):
        raise ValueError(f"start_pose = {value!r}; expected finite (x m, y m, yaw rad)")
    return x, y, yaw


@njit(cache=True, nogil=True)
def pose_matrix(mat, qpos, adr):
    """A new 4x4 world<-body pose: rotation ``mat`` (9,) row-major, translation
    ``qpos[adr : adr + 3]`` (a free joint's position)."""
    T = np.zeros((4, 4))
    for i in range(3):
        for j in range(3):
            T[i, j] = mat[3 * i + j]
        T[i, 3] = qpos[adr + i]
    T[3, 3] = 1.0
    return T


@njit(cache=True, nogil=True)
def pose_from_qpos_into(qpos, adr, out):
    """:func:`slamgym.transforms.pose_from_qpos` of ``qpos[adr : adr + 7]`` written into
    ``out`` (4x4), with the same arithmetic."""
    w, x, y, z = qpos[adr + 3], qpos[adr + 4], qpos[adr + 5], qpos[adr + 6]
    out[0, 0], out[0, 1], out[0, 2] = (
        1 - 2 * (y * y + z * z),
        2 * (x * y - w * z),
        2 * (x * z + w * y),
    )
    out[1, 0], out[1, 1], out[1, 2] = (
        2 * (x * y + w * z),
        1 - 2 * (x * x + z * z),
        2 * (y * z - w * x),
    )
    out[2, 0], out[2, 1], out[2, 2] = (
        2 * (x * z - w * y),
        2 * (y * z + w * x),
        1 - 2 * (x * x + y * y),
    )
    for i in range(3):
        out[i, 3] = qpos[adr + i]
        out[3, i] = 0.0
    out[3, 3] = 1.0
