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
        c = self.config
        if self._axes is not None:
            gyro, accel = self._axes[0] @ gyro, self._axes[1] @ accel
        self._gyro_bias += rng.normal(0.0, c.gyro_bias_stability * self._walk, 3)
        self._accel_bias += rng.normal(0.0, c.accel_bias_stability * self._walk, 3)
        g = gyro + self._gyro_bias + rng.normal(0.0, c.gyro_noise_std, 3)
        a = accel + self._accel_bias + rng.normal(0.0, c.accel_noise_std, 3)
        out[0:3] = g
        out[3:6] = a
        if c.true_orientation:
            out[6:10] = true_quat
        else:
            self._integrate(g, a)
            out[6:10] = self._quat

    def _integrate(self, gyro: np.ndarray, accel: np.ndarray) -> None:
        # Scalar float math: on 3-vectors numpy's per-call overhead is most of the cost
        # (20 samples per LiDAR step), and the arithmetic is the same.
        gx, gy, gz = gyro.tolist()
        ax, ay, az = accel.tolist()
        gain = self.config.orientation_gain
        norm_a = math.sqrt(ax * ax + ay * ay + az * az)
        w, x, y, z = self._quat.tolist()
        if gain > 0 and abs(norm_a - GRAVITY) < 0.5:
            # Mahony-style correction: rotate the estimated "up" toward the measured one.
            ux, uy, uz = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
            bx, by, bz = ax / norm_a, ay / norm_a, az / norm_a
            gx += gain * (by * uz - bz * uy)
            gy += gain * (bz * ux - bx * uz)
            gz += gain * (bx * uy - by * ux)
        rate = math.sqrt(gx * gx + gy * gy + gz * gz)
        if rate > 0:
            half = rate * self.dt / 2
            s = math.sin(half)
            bw, bx, by, bz = math.cos(half), gx / rate * s, gy / rate * s, gz / rate * s
            qw = w * bw - x * bx - y * by - z * bz
            qx = w * bx + x * bw + y * bz - z * by
            qy = w * by - x * bz + y * bw + z * bx
            qz = w * bz + x * by - y * bx + z * bw
            n = math.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
            self._quat = np.array((qw / n, qx / n, qy / n, qz / n))
