"""The bag writer of ``slamgym record``: the streams of a SlamEnv to a rosbag2 bag (MCAP) with
the seed's topics, as the episode runs. The episode itself is driven by
:func:`slamgym.agents.record.record` (or :func:`~slamgym.agents.record.record_episode`).

Layout of a finished recording ``OUT/`` (a rosbag2 bag directory, readable by ROS 2 and rosbags):
``metadata.yaml`` and ``OUT.mcap`` (the bag), ``ground_truth.tum`` (world<-base_link, TUM) and
``slamgym.json`` (scenario, seed, sensor configuration, extrinsics, slamgym version, counts).
Topics, types and point layout: :mod:`slamgym.rosbag.messages`.

Nothing half written: the bag is written to ``OUT.partial/OUT/`` beside a ``PARTIAL.txt`` note;
only when it is complete does ``OUT.partial/OUT`` move to ``OUT`` (one rename). A process killed
mid-recording leaves ``OUT.partial/`` (marked by the note, its bag without ``metadata.yaml``) and
nothing under ``OUT``; a Python error removes ``OUT.partial`` on the way out. An existing
``OUT`` or ``OUT.partial`` is never overwritten.

Stamps are sim time in integer nanoseconds (``round(t * 1e9)``): every message's log time is
its header stamp, except ``/scan`` whose header stamp is the start of the revolution (the
per-point ``time`` counts from it) and whose log time is its end, when the scan is complete.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import time
from dataclasses import asdict, dataclass, field
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability
from rosbags.interfaces import QosTime as _QosTime
from rosbags.rosbag2 import StoragePlugin, Writer

from slamgym.frontend import FrontendSpec
from slamgym.odometry import DiffDriveOdometry
from slamgym.rosbag import messages as M
from slamgym.rosbag.errors import BagError
from slamgym.trajectory import Trajectory, write_tum

METADATA_FILE = "slamgym.json"
GROUND_TRUTH_FILE = "ground_truth.tum"
PARTIAL_SUFFIX = ".partial"
PARTIAL_NOTE = "PARTIAL.txt"
FORMAT = "slamgym-rosbag2/1"

_LATCHED = Qos(  # /tf_static: transient local, so a late subscriber of a replay still gets it
    QosHistory.KEEP_LAST,
    1,
    QosReliability.RELIABLE,
    QosDurability.TRANSIENT_LOCAL,
    _QosTime(0, 0),
    _QosTime(0, 0),
    QosLiveliness.AUTOMATIC,
    _QosTime(0, 0),
    False,
)


@dataclass
class RecordSummary:
    path: str
    steps: int
    sim_seconds: float
    wall_seconds: float
    real_time_factor: float
    counts: dict[str, int] = field(default_factory=dict)

    def lines(self) -> list[str]:
        rows = [f"wrote {self.path}: {self.steps} scans, {self.sim_seconds:.1f} s simulated"]
        for topic, n in self.counts.items():
            rate = n / self.sim_seconds if self.sim_seconds > 0 else float("nan")
            rows.append(f"  {topic:<20} {n:7d} msgs  {rate:7.1f} Hz")
        rows.append(
            f"real-time factor {self.real_time_factor:.2f} x ({self.wall_seconds:.1f} s wall)"
        )
        return rows


def staging_path(out: Path) -> Path:
    return out.with_name(out.name + PARTIAL_SUFFIX)


class BagRecorder:
    """Writes the streams of a SlamEnv (wrapped or not) to a bag as the episode runs.

    ``start()``, then ``reset(obs, info)`` with the reset observation, ``step(obs, info)`` after
    every step, and ``finish(extra_metadata)`` (or ``abort()``). Reads the env's calibration
    (``env.unwrapped``), never its internal state: what is recorded is what ``obs`` and ``info``
    carry, so a replay can give them back.
    """

    def __init__(self, env, out: str | os.PathLike, metadata: dict | None = None) -> None:
        self.env = env.unwrapped
        self.out = Path(out)
        self.staging = staging_path(self.out)
        self.metadata = dict(metadata or {})
        self.spec = FrontendSpec.from_env(self.env)
        self.wheel_odometry = DiffDriveOdometry(self.spec.wheel_radius, self.spec.wheel_base)
        self.imu_cov = M.ImuCovariance.from_config(self.env.imu.config)
        lidar = self.env.lidar.config  # per cell, row-major: direction, firing time, ring
        self._directions = [np.ascontiguousarray(d) for d in lidar.directions().reshape(-1, 3).T]
        self._cells = np.zeros(lidar.rings * lidar.columns, M.POINT_DTYPE)
        self._cells["time"] = np.tile(lidar.column_times, lidar.rings)
        self._cells["ring"] = np.repeat(np.arange(lidar.rings), lidar.columns)
        self._points = np.empty_like(self._cells)
        self._cell_words = self._cells.view(np.uint32).reshape(len(self._cells), -1)
        self._product = np.empty(len(self._cells))
        self._driver_offsets: np.ndarray | None = None
        self._z_offsets: np.ndarray | None = None
        self.writer: Writer | None = None
        self.connections: dict = {}
        self.steps = 0
        self._stamps: list[float] = []
        self._poses: list[np.ndarray] = []
        self._start_wall = 0.0
        self._last_ns, self._last_time = -1, 0.0

    # --- lifecycle -------------------------------------------------------------------------
    def start(self) -> None:
        if self.out.exists():
            raise BagError(f"{self.out} exists; not overwriting it (choose another OUT)")
        try:
            self.staging.mkdir(parents=True)
        except FileExistsError:
            raise BagError(
                f"{self.staging} exists: an earlier recording to {self.out} did not finish "
                f"(see {self.staging / PARTIAL_NOTE}); delete it or choose another OUT"
            ) from None
        (self.staging / PARTIAL_NOTE).write_text(
            f"INCOMPLETE slamgym recording of {self.out.name}, started "
            f"{datetime.now(timezone.utc).isoformat(timespec='seconds')} by process "
            f"{os.getpid()}.\nIf that process is gone, the recording was interrupted: the bag "
            "in this folder has no metadata.yaml and is not a usable sequence. Delete this "
            "folder to record again.\n"
        )
        self.writer = Writer(
            self.staging / self.out.name, version=9, storage_plugin=StoragePlugin.MCAP
        )
        self.writer.open()
        for topic, msgtype in M.TOPIC_TYPES.items():
            if topic == M.CAMERA and self.env.camera is None:
                continue
            qos = [_LATCHED] if topic == M.TF_STATIC else []
            self.connections[topic] = self.writer.add_connection(
                topic, msgtype, typestore=M.TYPESTORE, offered_qos_profiles=qos
            )
        self._start_wall = time.perf_counter()

    def _write(self, topic: str, ns: int, msg) -> None:
        self.writer.write(self.connections[topic], ns, M.serialize(msg))

    def reset(self, obs: dict, info: dict) -> None:
        """The reset observation: t = 0, static transforms, the first truth and odometry."""
        ns = M.to_ns(info["time"])
        gt = np.asarray(info["ground_truth"]["pose"], dtype=float)
        statics = [M.transform_stamped(ns, M.WORLD, M.ODOM_FRAME, gt)]  # odom = the start pose
        for key, frame in M.SENSOR_FRAMES.items():
            statics.append(M.transform_stamped(ns, M.BASE_LINK, frame, self.env.extrinsics[key]))
        self._write(M.TF_STATIC, ns, M.tf_message(statics))
        self.wheel_odometry.reset()
        # the driver's per-laser origin heights, added to z as lidar_points does
        unit = getattr(self.env.lidar, "unit", None)
        self._driver_offsets = None if unit is None else np.asarray(unit.driver_offsets, float)
        self._z_offsets = None
        if self._driver_offsets is not None:
            self._z_offsets = np.repeat(self._driver_offsets, self.env.lidar.config.columns)
        self._initial_attitude = [float(v) for v in np.asarray(obs["imu"])[0, 6:10]]
        self._states(obs, info, ns)

    def step(self, obs: dict, info: dict) -> None:
        end = M.to_ns(info["time"])
        start = end - M.to_ns(self.spec.lidar_period)
        for t, sample in zip(info["imu_time"], obs["imu"]):
            ns = M.to_ns(t)
            self._write(M.CLOCK, ns, M.clock(ns))
            self._write(M.IMU, ns, M.imu(ns, sample, self.imu_cov))
        for t, image in info.get("camera_frames", ()):
            ns = M.to_ns(t)
            self._write(M.CAMERA, ns, M.compressed_image(ns, image))
        self._write(M.SCAN, end, self._cloud(start, obs["lidar"], obs.get("lidar_intensity")))
        self._states(obs, info, end)
        self.steps += 1

    def _cloud(self, ns: int, ranges: np.ndarray, reflectivity: np.ndarray | None = None):
        """/scan: the points of ``env.lidar_points(ranges)`` (tested equal), built in a reused
        per-cell buffer whose ring and time columns never change (this runs 10 times a second).
        ``intensity``: the observation's calibrated ``reflectivity`` when it has one, else the
        seed's synthetic ``env.lidar_intensity(ranges)``."""
        r = ranges.ravel()
        cells = self._cells
        for axis, direction in zip("xyz", self._directions):
            np.multiply(direction, r, out=self._product, dtype=np.float64)
            if axis == "z" and self._z_offsets is not None:
                self._product += self._z_offsets
            cells[axis] = self._product
        cells["range"] = r
        if reflectivity is not None:
            cells["intensity"] = reflectivity.ravel()
        else:
            cells["intensity"] = self.env.lidar_intensity(ranges).ravel()
        idx = np.flatnonzero(r)
        # gather whole 28-byte records as rows of uint32 (np.take on a structured dtype is ~20x
        # slower); the bytes are the same
        words = self._points.view(np.uint32).reshape(len(cells), -1)
        np.take(self._cell_words, idx, axis=0, out=words[: len(idx)])
        return M.point_cloud_message(ns, self._points[: len(idx)])

    def _states(self, obs: dict, info: dict, ns: int) -> None:
        """Encoders, wheel odometry (+ /tf) and ground truth at the end of a step."""
        if ns <= self._last_ns:
            raise BagError(f"time went from {self._last_ns} ns to {ns} ns; expected it to advance")
        t = info["time"]
        fe = self.wheel_odometry
        x0, y0, th0 = fe.x, fe.y, fe.theta
        odom = fe.update(obs["wheels"], t)
        dt = t - self._last_time
        if dt > 0:  # the twist eq. 3.1 gave this step, back from the integrated pose
            v = ((fe.x - x0) * math.cos(th0) + (fe.y - y0) * math.sin(th0)) / dt
            w = (fe.theta - th0) / dt
        else:
            v = w = 0.0
        self._write(M.JOINT_STATES, ns, M.joint_state(ns, obs["wheels"]))
        self._write(
            M.ODOM, ns, M.odometry(ns, M.ODOM_FRAME, M.BASE_LINK, odom, (v, 0, 0), (0, 0, w))
        )
        self._write(
            M.TF, ns, M.tf_message([M.transform_stamped(ns, M.ODOM_FRAME, M.BASE_LINK, odom)])
        )
        gt = info["ground_truth"]
        pose = np.asarray(gt["pose"], dtype=float)
        R = pose[:3, :3]
        self._write(
            M.GROUND_TRUTH,
            ns,
            M.odometry(
                ns,
                M.WORLD,
                M.BASE_LINK,
                pose,
                R.T @ gt["linear_velocity"],
                R.T @ gt["angular_velocity"],
            ),
        )
        self._stamps.append(ns * 1e-9)
        self._poses.append(pose.copy())
        self._last_ns, self._last_time = ns, t

    def finish(self, extra: dict | None = None) -> RecordSummary:
        """Close the bag, add the TUM and JSON files, move it under its final name."""
        from importlib.metadata import version

        wall = time.perf_counter() - self._start_wall
        self._write(M.CLOCK, self._last_ns, M.clock(self._last_ns))
        counts = {c.topic: self.writer.counts[c.id] for c in self.writer.connections}
        self.writer.close()
        self.writer = None
        bag = self.staging / self.out.name
        write_tum(
            Trajectory(np.asarray(self._stamps), np.asarray(self._poses)), bag / GROUND_TRUTH_FILE
        )
        sim = self._last_ns * 1e-9
        env = self.env
        meta = {
            "format": FORMAT,
            **self.metadata,
            "camera": env.camera is not None,
            "slamgym_version": _version("slamgym"),
            "rosbags_version": version("rosbags"),
            "config": {
                "lidar": asdict(env.lidar.config),
                "imu": asdict(env.imu.config),
                "encoder_ticks_per_rev": env.encoders.ticks_per_rev,
                "camera": asdict(env.camera.config) if env.camera is not None else None,
            },
            "extrinsics": {k: np.asarray(v).tolist() for k, v in env.extrinsics.items()},
            "profile": env.realism.name if hasattr(env, "realism") else None,
            "realism": env.realism.as_dict() if hasattr(env, "realism") else None,
            "unit": env.unit.as_dict() if getattr(env, "unit", None) is not None else None,
            # what /scan's intensity is: the unit's "calibrated_reflectivity" or "synthetic"
            "lidar_intensity": (
                "calibrated_reflectivity"
                if getattr(getattr(env, "sensors", None), "intensity", False)
                else "synthetic"
            ),
            "variation": env.variation.name if hasattr(env, "variation") else None,
            "episode_draws": (
                env.episode_draws.as_dict() if getattr(env, "episode_draws", None) else None
            ),
            "lidar_driver_offsets_m": (
                None if self._driver_offsets is None else self._driver_offsets.tolist()
            ),
            "initial_imu_orientation_wxyz": self._initial_attitude,
            "steps": self.steps,
            "sim_seconds": sim,
            "wall_seconds": wall,
            "real_time_factor": sim / wall if wall > 0 else None,
            "topics": counts,
            **(extra or {}),
        }
        (bag / METADATA_FILE).write_text(json.dumps(meta, indent=2) + "\n")
        if self.out.exists():
            raise BagError(f"{self.out} appeared while recording; the bag stays in {self.staging}")
        os.rename(bag, self.out)
        shutil.rmtree(self.staging)
        return RecordSummary(str(self.out), self.steps, sim, wall, sim / wall, counts)

    def abort(self) -> None:
        """Drop everything written so far (called on a Python error)."""
        if self.writer is not None:
            self.writer.abort()
            self.writer = None
        shutil.rmtree(self.staging, ignore_errors=True)


def _version(pkg: str) -> str | None:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(pkg)
    except PackageNotFoundError:
        return None
