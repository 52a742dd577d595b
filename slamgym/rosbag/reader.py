"""Read a bag with slamgym's topic layout back as the env's per-step observations.

:class:`BagReader` opens and checks a bag (complete, readable, the topics and types of
:mod:`slamgym.rosbag.messages` present), and streams it as :class:`Step` s: one per ``/scan``
revolution, with that revolution's IMU samples, camera frames, encoder angles and ground truth,
plus the state at the start (:meth:`BagReader.steps` yields it first, as ``scan=None``).
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from rosbags.rosbag2 import Reader

from slamgym.rosbag import messages as M
from slamgym.rosbag.errors import BagError
from slamgym.rosbag.record import METADATA_FILE, PARTIAL_NOTE, PARTIAL_SUFFIX

REQUIRED = (M.SCAN, M.IMU, M.JOINT_STATES, M.GROUND_TRUTH, M.TF_STATIC)


def checked_messages(
    path, reader, connections, deserialize
) -> Iterator[tuple[object, int, object]]:
    """(connection, log time ns, message) of ``connections`` from a rosbags ``reader``, in
    log-time order; a truncated bag or a message that does not decode is a :class:`BagError`
    naming ``path``, the message and its time."""
    it = reader.messages(connections=connections)
    count, last = 0, None
    while True:
        try:
            conn, ns, raw = next(it)
        except StopIteration:
            return
        except Exception as exc:
            raise BagError(
                f"{path}: unreadable after message {count} (log time {last} ns), "
                f"truncated or corrupt: {exc}"
            ) from exc
        try:
            msg = deserialize(raw, conn.msgtype)
        except Exception as exc:
            raise BagError(
                f"{path}: {conn.topic} message at {ns} ns does not decode as "
                f"{conn.msgtype} (corrupt?): {exc}"
            ) from exc
        count, last = count + 1, ns
        yield conn, ns, msg


@dataclass
class Step:
    """What one revolution (or, with ``scan is None``, the start) left in the bag.

    ``end_ns``: the stamp of the state (end of the revolution); ``scan``: the PointCloud2
    message; ``imu``: (K, 10) float64 rows of ``obs["imu"]`` with stamps ``imu_ns`` (K,);
    ``wheels`` (2,) rad; ``gt_pose`` world<-base_link; ``gt_twist`` (linear, angular) in
    base_link; ``camera``: ``[(ns, CompressedImage), ...]`` of the revolution.
    """

    end_ns: int
    scan: object | None
    imu: np.ndarray
    imu_ns: np.ndarray
    wheels: np.ndarray
    gt_pose: np.ndarray
    gt_twist: tuple[np.ndarray, np.ndarray]
    camera: list = field(default_factory=list)


class BagReader:
    """A checked, open bag. ``topics``: name -> (type, count); ``metadata``: slamgym.json (or
    ``{}`` for a bag recorded elsewhere); ``extrinsics``: base_link<-sensor from /tf_static."""

    def __init__(self, path: str | os.PathLike) -> None:
        path = Path(path)
        self.path = path
        if not path.exists():
            raise BagError(f"{path}: no such bag")
        if path.name.endswith(PARTIAL_SUFFIX) or (path / PARTIAL_NOTE).exists():
            raise BagError(
                f"{path} is an interrupted recording (see {PARTIAL_NOTE} in it), not a bag"
            )
        if path.is_dir() and not (path / "metadata.yaml").exists():
            raise BagError(
                f"{path} has no metadata.yaml: not a complete rosbag2 bag (its recording was "
                "interrupted, or this is not a bag folder)"
            )
        try:
            self.reader = Reader(path)
            self.reader.open()
        except Exception as exc:  # rosbags raises ReaderError, but also OSError/struct errors
            raise BagError(f"{path}: cannot open the bag (truncated or corrupt?): {exc}") from exc
        self.topics = {t: (info.msgtype, info.msgcount) for t, info in self.reader.topics.items()}
        self._check_topics()
        meta_file = path / METADATA_FILE
        self.metadata = json.loads(meta_file.read_text()) if meta_file.exists() else {}
        self.extrinsics = self._extrinsics()
        self.n_scans = self.topics[M.SCAN][1]

    def _check_topics(self) -> None:
        have = ", ".join(f"{t} ({ty})" for t, (ty, _) in sorted(self.topics.items()))
        for topic in REQUIRED:
            if topic not in self.topics:
                raise BagError(
                    f"{self.path}: no {topic} topic ({M.TOPIC_TYPES[topic]}); the bag has: {have}"
                )
        for topic, (msgtype, _) in self.topics.items():
            want = M.TOPIC_TYPES.get(topic)
            if want is not None and msgtype != want:
                raise BagError(f"{self.path}: {topic} has type {msgtype}; expected {want}")
        if self.topics[M.SCAN][1] == 0:
            raise BagError(f"{self.path}: {M.SCAN} has no messages")

    def _connections(self, topics) -> list:
        return [c for c in self.reader.connections if c.topic in topics]

    def _messages(self, topics) -> Iterator[tuple[str, int, object]]:
        """(topic, log time ns, message), in log-time order; errors name the message."""
        for conn, ns, msg in checked_messages(
            self.path, self.reader, self._connections(topics), M.deserialize
        ):
            yield conn.topic, ns, msg

    def _extrinsics(self) -> dict[str, np.ndarray]:
        found = {}
        for _, _, msg in self._messages([M.TF_STATIC]):
            for tr in msg.transforms:
                if tr.header.frame_id == M.BASE_LINK:
                    t = tr.transform
                    found[tr.child_frame_id] = M.pose_to_matrix(t.translation, t.rotation)
        out = {}
        for key, frame in M.SENSOR_FRAMES.items():
            if frame in found:
                out[key] = found[frame]
            elif key != "camera":
                raise BagError(
                    f"{self.path}: {M.TF_STATIC} has no base_link -> {frame} transform; found "
                    f"base_link -> {sorted(found)}"
                )
        return out

    def steps(self, imu_per_scan: int, period_ns: int) -> Iterator[Step]:
        """The start, then one :class:`Step` per scan, streamed (memory: one revolution)."""
        topics = [*REQUIRED, M.CAMERA] if M.CAMERA in self.topics else list(REQUIRED)
        topics.remove(M.TF_STATIC)
        imu: list[tuple[int, np.ndarray]] = []
        camera: list[tuple[int, object]] = []
        states: dict[int, dict] = {}
        scans: dict[int, object] = {}
        started = False

        def state(ns: int, need_scan: bool) -> Step:
            s = states.pop(ns, {})
            for key, topic in (("wheels", M.JOINT_STATES), ("gt", M.GROUND_TRUTH)):
                if key not in s:
                    raise BagError(f"{self.path}: no {topic} message at {ns} ns (a scan's end)")
            scan = scans.pop(ns) if need_scan else None
            samples = [x for x in imu if x[0] < ns]
            cams = [x for x in camera if x[0] < ns]
            del imu[: len(samples)], camera[: len(cams)]
            if need_scan and len(samples) != imu_per_scan:
                raise BagError(
                    f"{self.path}: the scan ending at {ns} ns has {len(samples)} {M.IMU} "
                    f"samples; expected {imu_per_scan}"
                )
            return Step(
                end_ns=ns,
                scan=scan,
                imu=np.array([x[1] for x in samples]).reshape(-1, 10),
                imu_ns=np.array([x[0] for x in samples], dtype=np.int64),
                wheels=s["wheels"],
                gt_pose=M.odometry_pose(s["gt"]),
                gt_twist=M.odometry_twist(s["gt"]),
                camera=cams if need_scan else [],
            )

        def ready(now: int | None) -> Iterator[Step]:
            nonlocal started
            if not started:
                first = min(states, default=None)
                if first is not None and (now is None or now > first):
                    started = True
                    imu_before = [x for x in imu if x[0] < first]
                    del imu[: len(imu_before)]
                    yield state(first, need_scan=False)
            for end in sorted(scans):
                if started and (now is None or now > end):
                    yield state(end, need_scan=True)

        for topic, ns, msg in self._messages(topics):
            yield from ready(ns)
            if topic == M.SCAN:
                end = M.stamp_ns(msg.header) + period_ns
                if end != ns:
                    raise BagError(
                        f"{self.path}: {M.SCAN} logged at {ns} ns but stamped {end - period_ns} "
                        f"ns; expected log time = stamp + one revolution ({period_ns} ns)"
                    )
                scans[end] = msg
            elif topic == M.IMU:
                imu.append((M.stamp_ns(msg.header), M.imu_sample(msg)))
            elif topic == M.CAMERA:
                camera.append((M.stamp_ns(msg.header), msg))
            elif topic == M.JOINT_STATES:
                states.setdefault(ns, {})["wheels"] = M.wheel_angles(msg)
            elif topic == M.GROUND_TRUTH:
                states.setdefault(ns, {})["gt"] = msg
        yield from ready(None)

    def close(self) -> None:
        self.reader.close()
