"""The front-end protocol: what an odometry/SLAM system sees, and what it must return.

Frames:

* ``base_link``: the robot body (x forward, y left, z up), on the driven wheels' axle.
* ``lidar`` / ``imu`` / ``camera``: the sensors, fixed on base_link; ``FrontendSpec.extrinsics``
  holds base_link<-sensor for each.
* ``odom``: the frame base_link had at the start of the sequence (time 0). A front-end's
  estimate is odom<-base_link, so it is the identity at the start.

A front-end is driven as ``reset(spec)`` once, then ``update(obs, time)`` for every observation
(the reset observation included), and returns its current 4x4 odom<-base_link estimate. It gets
the observation dict of the env and the sim time, never ``info`` or any ground truth.

:func:`make_frontend` builds one by name without importing the systems themselves: the built-in
names are entry points of the group ``slamgym.frontends`` (pyproject), which any installed
package can extend, and ``"package.module:factory"`` names a factory directly.
"""

from __future__ import annotations

import abc
import importlib
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from importlib.metadata import entry_points
from typing import Any

import numpy as np

from slamgym import constants as C

# ranges (rings, columns) -> (points (M,3) lidar frame, times (M,) s since scan start, rings (M,))
LidarPoints = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class FrontendSpec:
    """What the robot knows about itself without ground truth: its calibration and sensors.

    ``extrinsics``: sensor name -> 4x4 base_link<-sensor. ``encoder_resolution``: rad per tick.
    ``lidar_period``: s per revolution (one scan). ``lidar_points``: the LiDAR driver's
    ranges -> points conversion (each point in the sensor frame at its own firing time).
    """

    extrinsics: dict[str, np.ndarray]
    wheel_radius: float
    wheel_base: float
    encoder_resolution: float
    lidar_rings: int
    lidar_columns: int
    lidar_min_range: float
    lidar_max_range: float
    lidar_period: float
    lidar_points: LidarPoints = field(repr=False)
    imu_rate_hz: float

    @classmethod
    def nominal(cls, extrinsics: dict[str, np.ndarray], lidar_points: LidarPoints) -> FrontendSpec:
        """The robot's data-sheet calibration (VLP-16, 4096-tick encoders, 200 Hz IMU), for data
        that comes without an env (synthetic scans, recorded sequences)."""
        return cls(
            extrinsics=extrinsics,
            wheel_radius=C.WHEEL_RADIUS,
            wheel_base=C.WHEEL_BASE,
            encoder_resolution=2 * math.pi / 4096,
            lidar_rings=C.LIDAR_RINGS,
            lidar_columns=C.LIDAR_COLUMNS,
            lidar_min_range=C.LIDAR_MIN_RANGE,
            lidar_max_range=C.LIDAR_MAX_RANGE,
            lidar_period=C.LIDAR_PERIOD,
            lidar_points=lidar_points,
            imu_rate_hz=1.0 / C.PHYSICS_TIMESTEP,
        )

    @classmethod
    def from_env(cls, env) -> FrontendSpec:
        """Read the calibration off an env (wrapped or not); never its state or ``info``.

        Duck-typed: ``env.unwrapped`` needs ``extrinsics``, ``lidar.config`` (rings, columns,
        min_range, max_range, period), ``encoders.resolution``, ``lidar_points`` and
        ``imu.config.rate_hz``, as SlamEnv and the bag replay env have; nothing else is read.
        """
        u = env.unwrapped
        lidar = u.lidar.config
        return cls(
            extrinsics={k: np.array(v, dtype=float) for k, v in u.extrinsics.items()},
            wheel_radius=C.WHEEL_RADIUS,
            wheel_base=C.WHEEL_BASE,
            encoder_resolution=float(u.encoders.resolution),
            lidar_rings=int(lidar.rings),
            lidar_columns=int(lidar.columns),
            lidar_min_range=float(lidar.min_range),
            lidar_max_range=float(lidar.max_range),
            lidar_period=float(lidar.period),
            lidar_points=u.lidar_points,
            imu_rate_hz=float(u.imu.config.rate_hz),
        )


class Frontend(abc.ABC):
    """An odometry or SLAM system under test. Subclasses set ``name``."""

    name: str = "frontend"

    @abc.abstractmethod
    def reset(self, spec: FrontendSpec) -> None:
        """Start a new sequence; the next estimate is relative to the robot's pose now."""

    @abc.abstractmethod
    def update(self, obs: dict[str, Any], time: float) -> np.ndarray:
        """Consume one observation (sim ``time`` in s); return the 4x4 odom<-base_link."""

    @abc.abstractmethod
    def config(self) -> dict[str, Any]:
        """The resolved configuration as plain JSON-able data, to store next to results."""

    def requires(self) -> frozenset[str]:
        """The observation keys this front-end reads (``lidar``, ``imu``, ``wheels``, ...), so
        a replay can skip it on a recording without them; ``wheels`` is also met by ``odom``
        (a recorded odometry, read by the ``wheel`` front-end). Default: none declared (it is
        run, and fails if it needs what is missing)."""
        return frozenset()


def imu_samples(obs: dict[str, Any], missing: str, allow_empty: bool = False) -> np.ndarray:
    """``obs["imu"]`` as a (K, 10) float array (gyro xyz, accel xyz, quaternion wxyz), K >= 1
    (or K >= 0 with ``allow_empty``: a recording's IMU may leave a revolution without a
    sample). ``missing``: the KeyError's message when the observation has none."""
    if "imu" not in obs:
        raise KeyError(missing)
    imu = np.asarray(obs["imu"], dtype=np.float64)
    if imu.ndim == 1 and imu.size == 0:
        imu = imu.reshape(0, 10)
    if imu.ndim != 2 or imu.shape[1] != 10 or (len(imu) == 0 and not allow_empty):
        least = 0 if allow_empty else 1
        raise ValueError(f"obs['imu'] must have shape (K, 10) with K >= {least}, got {imu.shape}")
    return imu


def imu_sample_period(spec: FrontendSpec, k: int) -> float:
    """The time (s) each of a revolution's ``k`` IMU samples stands for: ``1 / imu_rate_hz``
    when ``k`` is the rate's whole number per revolution (the simulator's 20 at 200 Hz), else
    ``lidar_period / k``, so the gyro integrates over exactly one revolution whatever the rate
    (a 31 Hz IMU gives 3 or 4 samples a scan; the samples are taken as evenly spread)."""
    if k == round(spec.lidar_period * spec.imu_rate_hz):
        return 1.0 / spec.imu_rate_hz
    return spec.lidar_period / k


ENTRY_POINT_GROUP = "slamgym.frontends"
_FACTORY_PATH = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_][\w.]*$")  # package.module:factory


class UnknownFrontendError(ValueError):
    """A front-end name that is neither registered nor a ``package.module:factory`` path."""


def frontend_names() -> list[str]:
    """The names registered under the entry-point group ``slamgym.frontends``, sorted."""
    return sorted({ep.name for ep in entry_points(group=ENTRY_POINT_GROUP)})


def frontend_factory(
    name: str, registry: Mapping[str, Callable[..., Frontend]] | None = None
) -> Callable[..., Frontend]:
    """The factory ``name`` stands for: ``registry[name]`` when given and present, else the
    entry point ``name`` of ``slamgym.frontends``, else the ``package.module:factory`` path."""
    if registry is not None and name in registry:
        return registry[name]
    if _FACTORY_PATH.match(name):
        return _load_factory(name)
    found = entry_points(group=ENTRY_POINT_GROUP, name=name)
    if found:
        return next(iter(found)).load()
    known = sorted(set(registry or ()) | set(frontend_names()))
    if not known:
        raise UnknownFrontendError(
            f"unknown front-end {name!r}: no front-ends are registered under the entry-point "
            f"group {ENTRY_POINT_GROUP!r} (install slamgym, e.g. pip install -e .), and it is "
            "not a 'package.module:factory' path"
        )
    raise UnknownFrontendError(
        f"unknown front-end {name!r}; valid names: {', '.join(known)} (the registry and the "
        f"entry points of {ENTRY_POINT_GROUP!r}), or a 'package.module:factory' path"
    )


def _load_factory(path: str) -> Callable[..., Frontend]:
    module_name, _, attrs = path.partition(":")
    try:
        obj = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name != module_name and not module_name.startswith(f"{exc.name}."):
            raise  # the module exists but one of its own imports failed
        raise UnknownFrontendError(
            f"front-end {path!r}: no module named {exc.name!r}; expected 'package.module:factory'"
        ) from None
    for attr in attrs.split("."):
        try:
            obj = getattr(obj, attr)
        except AttributeError:
            raise UnknownFrontendError(
                f"front-end {path!r}: {module_name} has no attribute {attrs!r}"
            ) from None
    if not callable(obj):
        raise UnknownFrontendError(f"front-end {path!r} is a {type(obj).__name__}, not a factory")
    return obj


def make_frontend(name: str, **kwargs) -> Frontend:
    """A new front-end: ``name`` is a registered name (``wheel``, ``kiss-icp``, ...; see
    :func:`frontend_names`) or ``"package.module:factory"``; ``kwargs`` go to the factory."""
    return frontend_factory(name)(**kwargs)
