"""Front-end registry: name -> factory of a :class:`~slamgym.frontend.Frontend`.

Factories import their module lazily, so a front-end with heavy or optional dependencies costs
nothing until it is made. Add one in-process with ``FRONTENDS["name"] = factory`` (seen by this
process only), or for every process, the bench's workers and Ray tasks included, with an entry
point of the group ``slamgym.frontends`` or a ``"package.module:factory"`` name (see
:mod:`slamgym.frontend`, docs/frontends.md); the ``make_*`` factories below are the built-in
names' entry points (pyproject).
"""

from __future__ import annotations

from collections.abc import Callable

from slamgym.frontend import Frontend, FrontendSpec, frontend_factory, imu_samples


def make_wheel(**kw) -> Frontend:
    from slamgym.evaluation.frontends.wheel import WheelOdometry

    return WheelOdometry(**kw)


def make_kiss_icp(**kw) -> Frontend:
    from slamgym.evaluation.frontends.kiss_icp import KissIcpFrontend

    return KissIcpFrontend(**kw)


# KISS-ICP as the IILABS 3D benchmark ran it on the real iiLab VLP-16 data (its launch file
# run_kiss_icp_iilabs3d_velodyne_vlp_16.launch.py, JorgeDFR/3d_lidar_slam_benchmark_at_iilab):
# no deskew, 0.3-100 m, voxel 1.0 m, 20 points per voxel. The bench's own kiss-icp deskews and
# keeps 0.9-40 m; comparing with the real figures needs this one (docs/realism.md).
IILABS_KISS_ICP = {"deskew": False, "min_range": 0.3, "max_range": 100.0, "voxel_size": 1.0,
                   "max_points_per_voxel": 20}  # fmt: skip


def make_kiss_icp_iilabs(**kw) -> Frontend:
    from slamgym.evaluation.frontends.kiss_icp import KissIcpFrontend

    fe = KissIcpFrontend(**{**IILABS_KISS_ICP, **kw})
    fe.name = "kiss-icp-iilabs"
    return fe


def make_lidar(**kw) -> Frontend:
    from slamgym.evaluation.frontends.lidar import LidarOdometry

    return LidarOdometry(**kw)


def make_lidar_inertial(**kw) -> Frontend:
    from slamgym.evaluation.frontends.lidar_inertial import LidarInertialOdometry

    return LidarInertialOdometry(**kw)


def make_lego_loam(**kw) -> Frontend:
    from slamgym.evaluation.frontends.lego_loam import LegoLoam

    return LegoLoam(**kw)


def make_kiss_slam(**kw) -> Frontend:
    from slamgym.evaluation.frontends.kiss_slam import KissSlamFrontend

    return KissSlamFrontend(**kw)


def make_slamgym_pgo(**kw) -> Frontend:
    from slamgym.evaluation.frontends.slamgym_pgo import SlamgymPgo

    return SlamgymPgo(**kw)


def _vineslam(prior: str, kw: dict) -> Frontend:
    """The ``vineslam`` particle filter on the odometry ``prior`` (a ``prior=`` keyword wins)."""
    from slamgym.evaluation.frontends.vineslam import VineSlam

    return VineSlam(prior=kw.pop("prior", prior), **kw)


def make_vineslam(**kw) -> Frontend:
    return _vineslam("lidar", kw)  # the best prior as measured (README: VineSLAM)


def make_vineslam_wheel(**kw) -> Frontend:
    return _vineslam("wheel", kw)


def make_vineslam_lidar(**kw) -> Frontend:
    return _vineslam("lidar", kw)


def make_vineslam_lidar_inertial(**kw) -> Frontend:
    return _vineslam("lidar-inertial", kw)


def make_vineslam_pgo(prior: str = "lidar", odometry_options: dict | None = None, **kw) -> Frontend:
    """slamgym-pgo over the vineslam particle filter (the seed's future work, issue #19): the
    filter on odometry ``prior`` is the graph's odometry; ``odometry_options`` go to the filter,
    keywords to :class:`~.pgo.config.PgoConfig` (docs/vineslam.md).

    Three of pgo's defaults differ, because the filter localises in its own map rather than
    matching scans (docs/vineslam.md, "vineslam-pgo's own defaults"):

    * ``ground=False``: a step of the filter's pose can be a correction (a jump back onto the
      map after the wheels slipped on a ramp), not a wheeled robot's motion, and rebuilding that
      step's rise drops part of it. Attitude and floor levels still hold z.
    * ``wheel="off"``: the filter already moves a share of its particles by the wheels where
      its LiDAR prior fails, so pgo's wheel factors and the keyframes that the wheels' travel
      alone makes due count the wheels a second time (on the slippery zone, wheels spinning).
    * ``relinearize_threshold=1e-4``: pgo's 0.01 rad is above the graph's odometry, loop,
      attitude and floor rotation sigmas (<= 0.005 rad), which let the graph's yaw leave the
      filter's without any loop.
    """
    from slamgym.evaluation.frontends.slamgym_pgo import SlamgymPgo

    options = dict(odometry_options or {})
    if "prior" in options:
        raise ValueError("vineslam-pgo takes its filter's prior as prior=, not in odometry_options")
    options["prior"] = prior
    kw.setdefault("ground", False)
    kw.setdefault("wheel", "off")
    kw.setdefault("relinearize_threshold", 1e-4)
    return SlamgymPgo("vineslam", options, name="vineslam-pgo", **kw)


FRONTENDS: dict[str, Callable[..., Frontend]] = {
    "wheel": make_wheel,
    "kiss-icp": make_kiss_icp,
    "lidar": make_lidar,
    "lidar-inertial": make_lidar_inertial,
    "lego-loam": make_lego_loam,
    "kiss-slam": make_kiss_slam,
    "slamgym-pgo": make_slamgym_pgo,
    "vineslam": make_vineslam,
    "vineslam-wheel": make_vineslam_wheel,
    "vineslam-lidar": make_vineslam_lidar,
    "vineslam-lidar-inertial": make_vineslam_lidar_inertial,
    "vineslam-pgo": make_vineslam_pgo,
    "kiss-icp-iilabs": make_kiss_icp_iilabs,
}

# The systems of the benchmark (docs/design.md), the bench's default; the vineslam-<prior>
# variants (the prior comparison), vineslam-pgo (the seed's future work, built from two of
# the eight) and kiss-icp-iilabs (the real data's protocol) run only when named (or "all").
BENCHMARK_FRONTENDS = (
    "wheel",
    "kiss-icp",
    "lidar",
    "lidar-inertial",
    "lego-loam",
    "vineslam",
    "kiss-slam",
    "slamgym-pgo",
)


def make_frontend(name: str, **kw) -> Frontend:
    """A new front-end: ``name`` in :data:`FRONTENDS` first (so in-process additions work), then
    an entry point or ``package.module:factory`` (:func:`slamgym.frontend.make_frontend`);
    keyword arguments go to its constructor."""
    return frontend_factory(name, FRONTENDS)(**kw)


__all__ = [
    "BENCHMARK_FRONTENDS",
    "FRONTENDS",
    "Frontend",
    "FrontendSpec",
    "make_frontend",
    "make_kiss_icp",
    "make_kiss_slam",
    "make_lego_loam",
    "make_lidar",
    "make_lidar_inertial",
    "make_slamgym_pgo",
    "make_vineslam",
    "make_vineslam_lidar",
    "make_vineslam_lidar_inertial",
    "make_vineslam_pgo",
    "make_vineslam_wheel",
    "make_wheel",
    "imu_samples",
]
