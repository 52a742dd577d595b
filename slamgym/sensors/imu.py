"""IMU at 200 Hz: gyro, accelerometer (gravity included) and an orientation estimate.

MuJoCo computes the true angular rate and proper acceleration at the IMU site (its ``gyro`` and
``accelerometer`` sensors); MuJoCo ignores MJCF noise, so white noise and a bias random walk are
drawn here from the env's seeded RNG. Orientation is what a MEMS IMU's on-board attitude filter
reports: the noisy gyro integrated, with roll and pitch slowly pulled toward the accelerometer's
gravity direction. Its yaw therefore drifts with the gyro bias, as a real one does.

Defaults are from the Analog Devices ADIS16470 datasheet (Rev. C, typical values):
angular random walk 0.34 deg/sqrt(h), in-run gyro bias stability 8 deg/h, velocity random walk
0.037 m/s/sqrt(h), in-run accelerometer bias stability 13 micro-g. A discrete sample's white-noise
std is density * sqrt(rate); the bias random walk density is set so that the bias drifts by the
in-run stability over 100 s, and the turn-on bias left after a standstill calibration is drawn
with the in-run stability as its std.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

GRAVITY = 9.81
_DEG = math.pi / 180.0


@dataclass(frozen=True)
class ImuConfig:
    """IMU noise model; densities are continuous-time (per sqrt(Hz)), rates in Hz."""

    rate_hz: float = 200.0
    gyro_noise_density: float = 0.34 * _DEG / 60.0  # rad/s/sqrt(Hz)  (ARW 0.34 deg/sqrt(h))
    gyro_bias_stability: float = 8.0 * _DEG / 3600.0  # rad/s
    accel_noise_density: float = 0.037 / 60.0  # m/s^2/sqrt(Hz) (VRW 0.037 m/s/sqrt(h))
    accel_bias_stability: float = 13e-6 * GRAVITY  # m/s^2
    bias_correlation_s: float = 100.0  # bias drifts by its stability over this time
    orientation_gain: float = 0.02  # rad/s per unit gravity-direction error (attitude filter)
    true_orientation: bool = False  # report the true attitude instead of the filter's

    def __post_init__(self) -> None:
        for name in (
            "gyro_noise_density",
            "gyro_bias_stability",
            "accel_noise_density",
            "accel_bias_stability",
            "orientation_gain",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"ImuConfig.{name} = {value!r}; expected a finite value >= 0")
        if not (self.rate_hz > 0 and self.bias_correlation_s > 0):
            raise ValueError(
                f"ImuConfig rate_hz={self.rate_hz!r}, bias_correlation_s="
                f"{self.bias_correlation_s!r}; expected positive values"
            )

    @property
    def gyro_noise_std(self) -> float:
        """Std of one gyro sample's white noise (rad/s)."""
        return self.gyro_noise_density * math.sqrt(self.rate_hz)

    @property
    def accel_noise_std(self) -> float:
        """Std of one accelerometer sample's white noise (m/s^2)."""
        return self.accel_noise_density * math.sqrt(self.rate_hz)

    @classmethod
    def ideal(cls) -> ImuConfig:
        """No noise, no bias: the true rates, accelerations and orientation."""
        return cls(
            gyro_noise_density=0.0,
            gyro_bias_stability=0.0,
            accel_noise_density=0.0,
            accel_bias_stability=0.0,
            true_orientation=True,
        )


class Imu:
    """Turns the true rate, proper acceleration and orientation into noisy IMU samples."""

    def __init__(self, config: ImuConfig) -> None:
        self.config = config
        self.dt = 1.0 / config.rate_hz
        self._gyro_bias = np.zeros(3)
        self._accel_bias = np.zeros(3)
        self._quat = np.array([1.0, 0.0, 0.0, 0.0])
        self._axes: tuple[np.ndarray, np.ndarray] | None = None

    def set_unit(self, gyro_axes: np.ndarray | None, accel_axes: np.ndarray | None = None) -> None:
        """This unit's sensitivity matrices (3x3: scale factors times axis misalignment), which
        map the true rate and acceleration to what the sensor measures; None: ideal axes."""
        if gyro_axes is None:
            self._axes = None
        else:
            self._axes = (np.asarray(gyro_axes, float), np.asarray(accel_axes, float))

    def reset(self, true_quat: np.ndarray, rng: np.random.Generator) -> None:
        """Start an episode: the filter starts at the true attitude, biases are drawn anew."""
        c = self.config
        self._gyro_bias = rng.normal(0.0, c.gyro_bias_stability, 3)
        self._accel_bias = rng.normal(0.0, c.accel_bias_stability, 3)
        self._quat = np.array(true_quat, dtype=float)
        self._walk = math.sqrt(self.dt / c.bias_correlation_s)

    @property
    def gyro_bias(self) -> np.ndarray:
        return self._gyro_bias.copy()

    def sample(
        self,
        gyro: np.ndarray,
        accel: np.ndarray,
        true_quat: np.ndarray,
        rng: np.random.Generator,
        out: np.ndarray,
    ) -> None:
        """Write one sample [gyro xyz, accel xyz, quat wxyz] into ``out`` (10,)."""
        true = np.concatenate([gyro, accel, true_quat])[None]
        self.samples(true, rng, out.reshape(1, 10))

    def samples(self, true: np.ndarray, rng: np.random.Generator, out: np.ndarray) -> None:
        """Write the samples of ``true`` (n, 10), rows [gyro xyz, accel xyz, quat wxyz] of the
        true rate, proper acceleration and attitude in time order, into ``out`` (n, 10).

        The same values from the same draws of ``rng`` as ``n`` calls of :meth:`sample`: per
        sample 3 gyro-bias steps, 3 accelerometer-bias steps, 3 gyro and 3 accelerometer noises.
        """
        n = len(true)
        if n == 0:
            return
        c = self.config
        gyro, accel = true[:, 0:3].copy(), true[:, 3:6].copy()
        if self._axes is not None:
            # row by row: numpy's 3x3 @ (3,) rounds differently from a batched matmul
            for k in range(n):
                gyro[k] = self._axes[0] @ gyro[k]
                accel[k] = self._axes[1] @ accel[k]
        z = rng.standard_normal((n, 4, 3))
        # rng.normal(0, s, 3) is 0.0 + s * z: the same arithmetic, one draw for all samples
        gyro_bias = _walk(self._gyro_bias, 0.0 + (c.gyro_bias_stability * self._walk) * z[:, 0])
        accel_bias = _walk(self._accel_bias, 0.0 + (c.accel_bias_stability * self._walk) * z[:, 1])
        self._gyro_bias, self._accel_bias = gyro_bias[-1].copy(), accel_bias[-1].copy()
        out[:, 0:3] = gyro + gyro_bias + (0.0 + c.gyro_noise_std * z[:, 2])
        out[:, 3:6] = accel + accel_bias + (0.0 + c.accel_noise_std * z[:, 3])
        if c.true_orientation:
            out[:, 6:10] = true[:, 6:10]
        else:
            _attitude(self._quat, out, c.orientation_gain, self.dt)
            self._quat = out[-1, 6:10].copy()


def _walk(start: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """(n, 3) bias after each of ``steps``, added one at a time from ``start``."""
    return np.cumsum(np.vstack([start, steps]), axis=0)[1:]


@njit(cache=True, nogil=True)
def _attitude(quat, out, gain, dt):
    """The on-board attitude filter over the samples ``out[:, 0:6]`` (noisy gyro, accel),
    from ``quat``; writes each sample's attitude into ``out[:, 6:10]``."""
    w, x, y, z = quat[0], quat[1], quat[2], quat[3]
    for k in range(out.shape[0]):
        gx, gy, gz = out[k, 0], out[k, 1], out[k, 2]
        ax, ay, az = out[k, 3], out[k, 4], out[k, 5]
        norm_a = math.sqrt(ax * ax + ay * ay + az * az)
        if gain > 0 and abs(norm_a - GRAVITY) < 0.5:
            # Mahony-style correction: rotate the estimated "up" toward the measured one.
            ux, uy, uz = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
            bx, by, bz = ax / norm_a, ay / norm_a, az / norm_a
            gx += gain * (by * uz - bz * uy)
            gy += gain * (bz * ux - bx * uz)
            gz += gain * (bx * uy - by * ux)
        rate = math.sqrt(gx * gx + gy * gy + gz * gz)
        if rate > 0:
            half = rate * dt / 2
            s = math.sin(half)
            bw, bx, by, bz = math.cos(half), gx / rate * s, gy / rate * s, gz / rate * s
            qw = w * bw - x * bx - y * by - z * bz
            qx = w * bx + x * bw + y * bz - z * by
            qy = w * by - x * bz + y * bw + z * bx
            qz = w * bz + x * by - y * bx + z * bw
            n = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
            w, x, y, z = qw / n, qx / n, qy / n, qz / n
        out[k, 6], out[k, 7], out[k, 8], out[k, 9] = w, x, y, z
