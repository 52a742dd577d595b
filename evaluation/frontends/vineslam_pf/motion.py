"""Particle propagation: the odometry prior's relative motion plus noise scaled with it.

Every particle i moves by the prior's motion ``delta`` = base_link(k-1)<-base_link(k) between
two scans, composed in its own body frame, then by a random perturbation in that frame:

    T_i <- T_i  delta  [Exp(phi_i) | rho_i],   rho_i, phi_i ~ N(0, diag(sigma^2)),

with the translational and rotational standard deviations growing with the motion (the usual
odometry motion model, Thrun et al. ch. 5.4, in 3-D):

    sigma_trans = floor_trans + k_tt |d| + k_tr |theta|     (m)
    sigma_rot   = floor_rot   + k_rr |theta| + k_rt |d|     (rad)

where |d| (m) and |theta| (rad) are the length and angle of ``delta``. The floors keep the
cloud alive while the robot stands still. The perturbation is drawn per axis in the body
frame (x forward, y left, z up); ``planar_scale`` scales the z / roll / pitch parts, which a
wheel prior cannot observe but the floor and ramps can.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from slamgym.evaluation.frontends.vineslam_pf.particles import ParticleSet


class MotionError(ValueError):
    """A motion-noise parameter or a relative motion that is not valid."""


@dataclass(frozen=True)
class MotionNoise:
    """Standard deviations of the motion noise (see the module docstring); all >= 0."""

    floor_trans: float = 0.005  # m per update
    floor_rot: float = math.radians(0.1)  # rad per update
    k_tt: float = 0.05  # m of noise per m travelled
    k_tr: float = 0.02  # m of noise per rad turned
    k_rr: float = 0.05  # rad of noise per rad turned
    k_rt: float = math.radians(1.0)  # rad of noise per m travelled
    off_plane_scale: float = 1.0  # z, roll, pitch noise as a fraction of the in-plane noise

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
                raise MotionError(f"MotionNoise.{name} must be a finite number >= 0, got {value!r}")

    def sigmas(self, delta: np.ndarray) -> tuple[float, float]:
        """(sigma_trans m, sigma_rot rad) for the 4x4 relative motion ``delta``."""
        d = float(np.linalg.norm(delta[:3, 3]))
        theta = float(np.linalg.norm(Rotation.from_matrix(delta[:3, :3]).as_rotvec()))
        return (
            self.floor_trans + self.k_tt * d + self.k_tr * theta,
            self.floor_rot + self.k_rr * theta + self.k_rt * d,
        )


def propagate(
    particles: ParticleSet,
    delta: np.ndarray,
    noise: MotionNoise,
    rng: np.random.Generator,
    index: np.ndarray | None = None,
    extra_trans: float = 0.0,
) -> ParticleSet:
    """Move every particle (or those at ``index``, an integer or boolean array) by ``delta``
    (4x4 base_link(k-1)<-base_link(k)) and the motion noise, in place; returns the same set.
    ``extra_trans`` (m, >= 0) is added to the standard deviation along body x and y, where
    the wheels drive and slip (the filter's slip evidence,
    :class:`~slamgym.evaluation.frontends.vineslam.VineSlam`); z keeps its share of the
    motion's noise. Weights are left unchanged."""
    delta = np.asarray(delta, dtype=float)
    if delta.shape != (4, 4) or not np.all(np.isfinite(delta)):
        raise MotionError(f"delta must be a finite 4x4 transform, got shape {delta.shape}")
    if not (math.isfinite(extra_trans) and extra_trans >= 0):
        raise MotionError(f"extra_trans must be a finite number >= 0 (m), got {extra_trans!r}")
    sel = np.arange(len(particles)) if index is None else np.arange(len(particles))[index]
    n = len(sel)
    s_t, s_r = noise.sigmas(delta)
    off = noise.off_plane_scale
    scale = np.array([s_t + extra_trans, s_t + extra_trans, s_t * off])  # body x, y, z
    rho = rng.normal(0.0, 1.0, (n, 3)) * scale
    phi = rng.normal(0.0, 1.0, (n, 3)) * (s_r * np.array([off, off, 1.0]))  # roll, pitch, yaw
    E = Rotation.from_rotvec(phi).as_matrix()
    # T_i delta [E | rho]: translation t + R (d + R_delta rho), rotation R R_delta E
    R_d, R = delta[:3, :3], particles.R[sel]
    particles.t[sel] = particles.t[sel] + np.einsum("nij,nj->ni", R, delta[:3, 3] + rho @ R_d.T)
    particles.R[sel] = R @ R_d @ E
    return particles


def deskew(points: np.ndarray, fraction: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """Points (M,3) of one revolution, each in the sensor frame at its firing time, moved into
    the sensor frame at the end of the revolution, for a sensor that moved by ``delta``
    (4x4 sensor(start)<-sensor(end)) at constant velocity over it. ``fraction`` (M,) in
    [0, 1] is the firing time over the revolution. With delta = Exp(xi), the sensor at
    fraction f is sensor(start) Exp(f xi), so end<-f = Exp((f - 1) xi); the rotation is
    scaled along its axis and the translation linearly (first order in the translation's
    coupling with the turn, a few mm per scan at the robot's speeds)."""
    rv = Rotation.from_matrix(delta[:3, :3]).as_rotvec()
    s = (np.asarray(fraction, dtype=float) - 1.0)[:, None]
    R = Rotation.from_rotvec(s * rv)
    return R.apply(points) + s * delta[:3, 3]
