"""The realism model: what makes the simulated robot's sensors and wheels as imperfect as a
real unit's, each effect with its source. ``Realism.realistic()`` is the default of every env,
``Realism.ideal()`` the exact, noise-free-geometry simulation (for debugging front-ends).

Two kinds of imperfection:

* a *unit's* fixed calibration error (a LiDAR's per-laser residuals, a robot's tyre radii): drawn
  once per episode from the episode's seed, as if each episode drove another robot of the same
  model; :class:`UnitDraws` holds the values, and recordings store them;
* per-sample noise (range noise, IMU noise): drawn from the env's ``np_random`` as it runs.

Each effect can be switched off on its own (``dataclasses.replace``), which is how the ablation
(``benchmarks/realism_ablation.py``) measures what each contributes. ``docs/realism.md`` lists
every value with its source and measured contribution.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields, replace

import numpy as np

from slamgym import constants as C

_DEG = math.pi / 180.0

#: VLP-16 per-laser vertical origin offsets (m), by elevation ascending (-15° ... +15°): the
#: beams leave the rotor at different heights. Velodyne VLP-16 User Manual 63-9243 Rev. D,
#: Table 9-1 p. 54 ("vertical correction", mm; "apply the vertical correction ... after
#: computing X, Y, Z"), the same as ``vert_offset_correction`` in ros-drivers/velodyne's
#: ``velodyne_pointcloud/params/VLP16db.yaml`` (ros2 branch). A driver that knows them, as this
#: one does, corrects for them.
VLP16_VERTICAL_OFFSETS_M = tuple(
    0.001 * v
    for v in (
        11.2, 9.7, 8.1, 6.6, 5.1, 3.7, 2.2, 0.7, -0.7, -2.2, -3.7, -5.1, -6.6, -8.1, -9.7, -11.2
    )
)  # fmt: skip


def _nonneg(obj, *names: str) -> None:
    for name in names:
        value = getattr(obj, name)
        if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
            raise ValueError(
                f"{type(obj).__name__}.{name} = {value!r}; expected a finite number >= 0"
            )


@dataclass(frozen=True)
class LidarRealism:
    """VLP-16 geometry, beam and surface. Lengths in m, angles in degrees."""

    #: the manual's per-laser origin heights, cast from and corrected by the driver
    vertical_offsets: bool = True
    #: per-laser factory-calibration residuals (1 σ), unknown to the driver, drawn per unit;
    #: no published σ exists for the VLP-16 (docs/realism.md): the realistic values are estimates
    elevation_error_deg: float = 0.0
    azimuth_error_deg: float = 0.0
    range_offset_error_m: float = 0.0
    #: range reported in whole steps of this (VLP-16 manual §9.3.1.3: "2 mm granularity")
    range_resolution_m: float = 0.0
    #: range noise grows as 1 / cos(incidence): the echo's amplitude falls as cos(incidence)
    #: (laser range equation) and the timing noise with it (Soudarissanane et al. 2009: beyond
    #: 60° the incidence angle dominates the point precision)
    incidence_noise: bool = False
    #: returns whose echo energy ρ cos θ / r² (the laser range equation, Wagner 2007) falls
    #: below the detector's threshold are lost
    dropout: bool = False
    #: a diffuse target of reflectivity ``threshold_reflectivity`` at normal incidence is just
    #: detected at ``threshold_range_m`` (the datasheet's 100 m; the 10 % target is an estimate:
    #: the datasheet names no reflectivity)
    threshold_range_m: float = 100.0
    threshold_reflectivity: float = 0.1
    #: the beam's footprint straddles depth edges between two columns: the echo is the mix of
    #: both surfaces (Hebert & Krotkov 1992, Image Vision Comput. 10:170; Tang et al. 2007)
    mixed_pixels: bool = False
    #: full horizontal beam divergence (mrad): no VLP-16 figure is published; the VLS-128
    #: manual's Table F-1 gives 3.0 (H) x 1.5 (V), an HDL manual's "4 in x 2 in at 100 ft"
    #: spot ~3.3 x 1.7 (an estimate for the VLP-16). The vertical 1.5 mrad is far inside the
    #: 2° ring spacing, so only columns mix.
    beam_divergence_mrad: float = 3.0
    #: two surfaces closer than this along the beam return one merged echo at the energy-
    #: weighted range; farther apart the stronger echo is reported (the "strongest return"
    #: mode). The VLS-128 manual (§6.2.3) separates returns only "one meter or more" apart
    #: (estimate for the VLP-16)
    echo_merge_m: float = 1.0

    def __post_init__(self) -> None:
        _nonneg(
            self, "elevation_error_deg", "azimuth_error_deg", "range_offset_error_m",
            "range_resolution_m", "beam_divergence_mrad", "echo_merge_m",
        )  # fmt: skip
        if not (self.threshold_range_m > 0 and 0 < self.threshold_reflectivity <= 1):
            raise ValueError(
                f"LidarRealism threshold_range_m = {self.threshold_range_m!r}, "
                f"threshold_reflectivity = {self.threshold_reflectivity!r}; expected > 0 and "
                "in (0, 1]"
            )

    @property
    def echo(self) -> bool:
        """Whether the echo's energy is modelled (from the materials' reflectivity): then
        scans also report each return's calibrated reflectivity."""
        return self.dropout or self.mixed_pixels

    @property
    def surface(self) -> bool:
        """Whether the scan needs the hits' normals and materials."""
        return self.incidence_noise or self.dropout or self.mixed_pixels


@dataclass(frozen=True)
class TyreRealism:
    """The driven wheels as the floor sees them, against the odometry's nominal r and b."""

    #: the loaded tyre's radius is this much below the nominal 0.16 m (Smieszek et al. 2020,
    #: Appl. Sci. 10:5490: an AGV wheel's rolling radius changes with its band's deformation)
    deflection_m: float = 0.0
    #: per-wheel radius error (1 σ, fraction of the radius), drawn per unit: Borenstein & Feng
    #: 1996's unequal wheel diameters (E_d)
    radius_error: float = 0.0
    #: lateral shift of each wheel's contact within the tread (1 σ, m), drawn per unit: their
    #: uncertain effective wheelbase (E_b); bounded by half the 80 mm tread
    contact_offset_m: float = 0.0

    def __post_init__(self) -> None:
        _nonneg(self, "deflection_m", "radius_error", "contact_offset_m")


@dataclass(frozen=True)
class ImuRealism:
    """IMU scale-factor and axis-misalignment errors left after the factory calibration
    ("factory calibrated sensitivity, bias, and axial alignment", ADIS16470 datasheet), drawn
    per unit (1 σ)."""

    gyro_scale_error: float = 0.0
    accel_scale_error: float = 0.0
    misalignment_deg: float = 0.0

    def __post_init__(self) -> None:
        _nonneg(self, "gyro_scale_error", "accel_scale_error", "misalignment_deg")


@dataclass(frozen=True)
class FloorRealism:
    """The hall floor's unevenness (:mod:`slamgym.floor`): a height field that just meets DIN
    18202 Table 3 ``din18202_row`` (0 = a perfect plane), the same hall in every episode."""

    #: 0 (flat), 3 (the standard class of industrial floors) or 4 (increased requirements)
    din18202_row: int = 0
    #: grid spacing (m); wavelengths below twice it are absent (the tyres bridge them)
    spacing_m: float = 0.1
    #: this fraction of straightedge measurements meets the table's limits (a construction
    #: choice: the standard gives limits, not a distribution)
    quantile: float = 0.95
    #: the hall's floor (fixed: every episode drives the same hall)
    seed: int = 0

    def __post_init__(self) -> None:
        if self.din18202_row not in (0, 3, 4):
            raise ValueError(
                f"FloorRealism.din18202_row = {self.din18202_row!r}; expected 0 (flat), 3 or 4"
            )
        if not (0.0 < self.quantile < 1.0):
            raise ValueError(f"FloorRealism.quantile = {self.quantile!r}; expected in (0, 1)")
        if not (math.isfinite(self.spacing_m) and 0.01 <= self.spacing_m <= 0.5):
            raise ValueError(f"FloorRealism.spacing_m = {self.spacing_m!r}; expected 0.01..0.5")

    @property
    def uneven(self) -> bool:
        return self.din18202_row != 0


@dataclass(frozen=True)
class Realism:
    """Every effect; see the module docstring. ``name`` labels the profile in outputs."""

    name: str = "custom"
    lidar: LidarRealism = field(default_factory=LidarRealism)
    tyres: TyreRealism = field(default_factory=TyreRealism)
    imu: ImuRealism = field(default_factory=ImuRealism)
    floor: FloorRealism = field(default_factory=FloorRealism)

    @classmethod
    def ideal(cls) -> Realism:
        """Exact geometry: nominal lasers, tyres and IMU axes; only the range noise
        (``LidarConfig.range_noise_std``) and the IMU's noise and biases (``ImuConfig``)
        remain, as in both profiles."""
        return cls(name="ideal", lidar=LidarRealism(vertical_offsets=False))

    @classmethod
    def realistic(cls) -> Realism:
        return cls(
            name="realistic",
            lidar=LidarRealism(
                vertical_offsets=True,  # manual Table 9-1
                elevation_error_deg=0.05,  # estimate
                azimuth_error_deg=0.0,  # the lasers sit in one column (manual p. 54)
                range_offset_error_m=0.01,  # estimate, within the datasheet's ±3 cm accuracy
                range_resolution_m=0.002,  # manual §9.3.1.3
                # off: its 1 / cos form has no verified source, and with the datasheet's 2 cm it
                # gives 16 cm on the floor at 6.5 m (83°), far noisier than real ground rings
                incidence_noise=False,
                dropout=True,
                mixed_pixels=True,  # 3.0 mrad: estimate (VLS-128 / HDL figures)
            ),
            tyres=TyreRealism(
                deflection_m=0.001,  # estimate: a solid polyurethane band under ~40 kg
                radius_error=0.002,  # estimate: ±0.3 mm on 0.16 m
                contact_offset_m=0.005,  # estimate, within ± half the tread
            ),
            imu=ImuRealism(
                gyro_scale_error=0.003,  # estimate
                accel_scale_error=0.003,  # estimate
                misalignment_deg=0.05,  # ADIS16475 (a sibling): ±0.1° axis to axis, as 2 σ
            ),
            floor=FloorRealism(din18202_row=3),  # DIN 18202's standard industrial floor
        )

    def without(self, effect: str) -> Realism:
        """This profile with one effect off, e.g. ``"lidar.dropout"`` or ``"tyres"``."""
        group, _, name = effect.partition(".")
        ideal = Realism.ideal()
        if group not in ("lidar", "tyres", "imu", "floor"):
            raise ValueError(
                f"effect {effect!r}; expected lidar[.x], tyres[.x], imu[.x] or floor[.x]"
            )
        part = getattr(self, group)
        if not name:
            return replace(self, name=f"{self.name}-{group}", **{group: getattr(ideal, group)})
        if name not in {f.name for f in fields(part)}:
            known = ", ".join(f"{group}.{f.name}" for f in fields(part))
            raise ValueError(f"effect {effect!r}; expected one of {known}")
        off = replace(part, **{name: getattr(getattr(ideal, group), name)})
        return replace(self, name=f"{self.name}-{effect}", **{group: off})

    @property
    def is_ideal(self) -> bool:
        """No effect on: the simulation of :meth:`ideal`, bit for bit (nothing is drawn)."""
        ideal = Realism.ideal()
        mine = (self.lidar, self.tyres, self.imu, self.floor.uneven)
        return mine == (ideal.lidar, ideal.tyres, ideal.imu, False)

    def as_dict(self) -> dict:
        return asdict(self)


def realism_profile(profile: str | Realism) -> Realism:
    """``"realistic"`` / ``"ideal"`` or a :class:`Realism`."""
    if isinstance(profile, Realism):
        return profile
    if profile == "realistic":
        return Realism.realistic()
    if profile == "ideal":
        return Realism.ideal()
    raise ValueError(f"profile = {profile!r}; expected 'realistic', 'ideal' or a Realism")


@dataclass(frozen=True)
class UnitDraws:
    """One robot's fixed errors, drawn from an episode's seed (plain lists: JSON-able)."""

    elevation_error_rad: tuple[float, ...]
    azimuth_error_rad: tuple[float, ...]
    range_offset_m: tuple[float, ...]
    wheel_radius_m: tuple[float, float]  # left, right, as the floor sees them
    contact_offset_m: tuple[float, float]  # outward shift of each wheel's contact (m)
    gyro_scale: tuple[float, float, float]
    accel_scale: tuple[float, float, float]
    misalignment_rad: tuple[float, float, float]  # small rotation of the IMU axes (rotvec)

    def as_dict(self) -> dict:
        return asdict(self)


def draw_unit(realism: Realism, rng: np.random.Generator) -> UnitDraws:
    """Draw a unit's errors. Every draw is made whatever the profile (zero σ gives zeros), so
    switching one effect off leaves the others' values unchanged."""
    lid, tyre, imu = realism.lidar, realism.tyres, realism.imu
    n = C.LIDAR_RINGS
    el = rng.standard_normal(n) * lid.elevation_error_deg * _DEG
    az = rng.standard_normal(n) * lid.azimuth_error_deg * _DEG
    rng_off = rng.standard_normal(n) * lid.range_offset_error_m
    loaded = C.WHEEL_RADIUS - tyre.deflection_m
    radius = loaded * (1.0 + tyre.radius_error * rng.standard_normal(2))
    contact = tyre.contact_offset_m * rng.standard_normal(2)
    gyro = 1.0 + imu.gyro_scale_error * rng.standard_normal(3)
    accel = 1.0 + imu.accel_scale_error * rng.standard_normal(3)
    mis = imu.misalignment_deg * _DEG * rng.standard_normal(3)

    def t(a):
        return tuple(float(v) for v in a)

    return UnitDraws(t(el), t(az), t(rng_off), t(radius), t(contact), t(gyro), t(accel), t(mis))


def imu_axes(draws: UnitDraws) -> tuple[np.ndarray, np.ndarray]:
    """The gyro's and accelerometer's sensitivity matrices: diag(scale) times the axes'
    misalignment rotation."""
    from scipy.spatial.transform import Rotation

    R = Rotation.from_rotvec(draws.misalignment_rad).as_matrix()
    return np.diag(draws.gyro_scale) @ R, np.diag(draws.accel_scale) @ R


def unit_rng(np_random: np.random.Generator) -> np.random.Generator:
    """A unit's own stream, drawn from the episode's generator, so its draws never shift the
    noise that follows them."""
    return np.random.default_rng(int(np_random.integers(2**63)))
