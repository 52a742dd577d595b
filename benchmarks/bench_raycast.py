"""LiDAR benchmark: the Vlp16 scan against plain ``mj_multiRay`` on the same model, in one run.

``bench_lidar(model, data)`` times, with ``time.perf_counter`` over ``repeats`` runs each:

* ``vlp16_scan``: a whole revolution as the env runs it (``begin_scan``, 20 ``cast_dynamic``,
  ``end_scan`` with range noise): Embree for the static world, culled ``mj_multiRay`` for people;
* ``vlp16_static``: ``end_scan`` alone (no moving geoms recorded);
* ``mj_multiray_one_origin``: one ``mj_multiRay`` call for the same 28,800 rays from the scan's
  first origin (groups 0 and 2, the robot excluded), the cheapest plain-MuJoCo scan;
* ``mj_multiray_per_column``: one ``mj_multiRay`` per column from its own (moving) origin, what
  a plain MuJoCo LiDAR with motion distortion costs.

Each entry holds ``median_ms`` and ``p95_ms``. Run ``python benchmarks/bench_raycast.py`` for a
table on the hall (``assets/scene_static.xml`` and ``scene_dynamic.xml`` when present, else a
synthetic 200-box hall with people).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np

from slamgym.constants import BASE_BODY, GROUP_DYNAMIC, GROUP_STATIC
from slamgym.sensors.lidar import LidarConfig, Vlp16
from slamgym.sensors.raycast import geomgroup_mask

ASSETS = Path(__file__).resolve().parents[1] / "assets"


def _stats(samples: list[float]) -> dict:
    ms = np.asarray(samples) * 1e3
    return {"median_ms": float(np.median(ms)), "p95_ms": float(np.percentile(ms, 95))}


def _scan_poses(T0: np.ndarray, substeps: int, period: float, v: float, omega: float):
    """world<-base_link at the substep boundaries of a revolution driving an arc (v, omega)."""
    t = np.arange(substeps + 1) * (period / substeps)
    yaw = omega * t
    poses = np.repeat(T0[None], substeps + 1, axis=0)
    c, s = np.cos(yaw), np.sin(yaw)
    Rz = np.zeros((len(t), 3, 3))
    Rz[:, 0, 0], Rz[:, 0, 1], Rz[:, 1, 0], Rz[:, 1, 1], Rz[:, 2, 2] = c, -s, s, c, 1.0
    poses[:, :3, :3] = Rz @ T0[:3, :3]
    fwd = v * t if omega == 0 else v / omega * np.sin(yaw)
    side = 0.0 * t if omega == 0 else v / omega * (1.0 - np.cos(yaw))
    poses[:, :3, 3] += np.outer(fwd, T0[:3, 0]) + np.outer(side, T0[:3, 1])
    return poses


def bench_lidar(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    repeats: int = 30,
    config: LidarConfig | None = None,
    nthreads: int = 1,
    speed: tuple[float, float] = (1.0, 0.5),
) -> dict:
    """Time the Vlp16 scan and plain ``mj_multiRay`` on ``model`` in the same run.

    ``data`` must hold current kinematics. The robot (body ``base_link``) drives an arc at
    ``speed`` = (m/s, rad/s) during the scan; a model without ``base_link`` gets the sensor at
    (0, 0, 1) m. Returns a dict of timings (``median_ms``, ``p95_ms``) and scene facts.
    """
    mujoco.mj_forward(model, data)
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, BASE_BODY)
    T0 = np.eye(4)
    extrinsic = None
    if body >= 0:
        T0[:3, :3] = data.xmat[body].reshape(3, 3)
        T0[:3, 3] = data.xpos[body]
    else:
        T0[2, 3] = 1.0
        extrinsic = np.eye(4)

    t0 = time.perf_counter()
    lidar = Vlp16(model, data, config, extrinsic=extrinsic, nthreads=nthreads)
    build_ms = (time.perf_counter() - t0) * 1e3
    cfg = lidar.config
    S = lidar.substeps
    poses = _scan_poses(T0, S, cfg.period, *speed)
    rng = np.random.default_rng(0)

    def full_scan():
        lidar.begin_scan()
        for k in range(S):
            lidar.cast_dynamic(data, k, poses[k], poses[k + 1])
        return lidar.end_scan(poses, rng)

    def static_scan():
        lidar.begin_scan()
        return lidar.end_scan(poses, rng)

    # the same rays for plain MuJoCo: per-column origins and world directions
    sensor = lidar.sensor_poses(poses)  # (C, 4, 4)
    dirs = np.einsum("cij,rcj->cri", sensor[:, :3, :3], lidar.directions)  # (C, R, 3)
    dirs = np.ascontiguousarray(dirs)
    origins = np.ascontiguousarray(sensor[:, :3, 3])
    n_cols, n_rings = dirs.shape[:2]
    n_rays = n_cols * n_rings
    group = geomgroup_mask([GROUP_STATIC, GROUP_DYNAMIC])
    geomid = np.empty((n_cols, n_rings), dtype=np.int32)
    dist = np.empty((n_cols, n_rings), dtype=np.float64)
    flat = dirs.reshape(n_cols, 3 * n_rings)
    cutoff = float(mujoco.mjMAXVAL)

    def multiray_one_origin():
        mujoco.mj_multiRay(
            model, data, origins[0], dirs.reshape(-1), group, 1, -1, geomid.reshape(-1),
            dist.reshape(-1), None, n_rays, cutoff,
        )  # fmt: skip

    def multiray_per_column():
        for c in range(n_cols):
            mujoco.mj_multiRay(
                model, data, origins[c], flat[c], group, 1, -1, geomid[c], dist[c], None,
                n_rings, cutoff,
            )  # fmt: skip

    results = {
        "rays": n_rays,
        "ngeom": int(model.ngeom),
        "static_triangles": int(lidar.static.n_triangles),
        "dynamic_geoms": int(len(lidar.dynamic.geom_ids)),
        "nthreads": int(nthreads),
        "build_ms": build_ms,
    }
    # interleave the contenders round by round, in a shuffled order, so that they see the same
    # machine load and none always runs with the caches another one left behind
    timers = {
        "vlp16_scan": full_scan,
        "vlp16_static": static_scan,
        "mj_multiray_one_origin": multiray_one_origin,
        "mj_multiray_per_column": multiray_per_column,
    }
    samples: dict[str, list[float]] = {name: [] for name in timers}
    for fn in timers.values():
        fn()  # warm-up
    names = list(timers)
    order_rng = np.random.default_rng(1)
    for _ in range(repeats):
        for i in order_rng.permutation(len(names)):
            t0 = time.perf_counter()
            timers[names[i]]()
            samples[names[i]].append(time.perf_counter() - t0)
    for name in timers:
        results[name] = _stats(samples[name])

    # sanity: the noise-free Vlp16 ranges equal MuJoCo's per-column cast of the same rays
    exact = Vlp16(model, data, LidarConfig(**{**cfg.__dict__, "range_noise_std": 0.0}),
                  extrinsic=lidar.extrinsic, nthreads=nthreads)  # fmt: skip
    exact.begin_scan()
    for k in range(S):
        exact.cast_dynamic(data, k)
    exact.end_scan(poses)
    multiray_per_column()
    ref = np.where(geomid >= 0, dist, np.inf).T
    ours = exact.last_true_ranges
    both = np.isfinite(ref) & np.isfinite(ours)
    results["agreement"] = {
        "same_hit_or_miss": float((np.isfinite(ref) == np.isfinite(ours)).mean()),
        "max_abs_diff_m": float(np.abs(ref[both] - ours[both]).max()) if both.any() else 0.0,
    }
    results["dynamic_columns_cast"] = int(exact.dynamic_columns_cast)
    med = {k: results[k]["median_ms"] for k in timers}
    results["speedup_vs_one_origin"] = med["mj_multiray_one_origin"] / med["vlp16_scan"]
    results["speedup_vs_per_column"] = med["mj_multiray_per_column"] / med["vlp16_scan"]
    return results


def synthetic_hall(n_boxes: int = 200, n_people: int = 4, seed: int = 0) -> tuple:
    """A 60 m x 40 m hall with ``n_boxes`` random boxes, people near the robot, and the robot."""
    rng = np.random.default_rng(seed)
    geoms = ['<geom class="static" type="plane" size="0 0 1"/>']
    for sx, sy, x, y in [(30, 0.2, 0, 20.2), (30, 0.2, 0, -20.2), (0.2, 20, 30.2, 0),
                         (0.2, 20, -30.2, 0)]:  # fmt: skip
        geoms.append(f'<geom class="static" type="box" size="{sx} {sy} 4" pos="{x} {y} 4"/>')
    while len(geoms) < n_boxes + 1:
        pos = rng.uniform([-28, -18, 0.0], [28, 18, 3.0])
        if np.hypot(pos[0], pos[1]) < 3.0:  # keep the robot's spot free
            continue
        size = rng.uniform(0.2, 1.5, 3)
        yaw = rng.uniform(0, 180)
        geoms.append(
            f'<geom class="static" type="box" pos="{pos[0]:.3f} {pos[1]:.3f} {pos[2]:.3f}" '
            f'size="{size[0]:.3f} {size[1]:.3f} {size[2]:.3f}" euler="0 0 {yaw:.1f}"/>'
        )
    for i in range(n_people):
        ang = 2 * np.pi * i / max(n_people, 1)
        x, y = 4.0 * np.cos(ang), 4.0 * np.sin(ang)
        geoms.append(
            f'<body name="pedestrian_{i}" mocap="true" pos="{x:.2f} {y:.2f} 0">'
            '<geom type="capsule" fromto="0 0 0.2 0 0 1.35" size="0.2" group="2"/>'
            '<geom type="sphere" pos="0 0 1.64" size="0.11" group="2"/></body>'
        )
    xml = f"""<mujoco model="synthetic_hall">
  <include file="{ASSETS / "common.xml"}"/>
  <include file="{ASSETS / "robot.xml"}"/>
  <worldbody>{"".join(geoms)}</worldbody>
</mujoco>"""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "synthetic_hall.xml"
        path.write_text(xml)
        model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def format_table(name: str, r: dict) -> str:
    rows = [
        ("Vlp16 scan (static + dynamic)", r["vlp16_scan"]),
        ("Vlp16 static only", r["vlp16_static"]),
        ("mj_multiRay, one origin", r["mj_multiray_one_origin"]),
        ("mj_multiRay, per column", r["mj_multiray_per_column"]),
    ]
    lines = [
        f"{name}: {r['ngeom']} geoms, {r['static_triangles']} static triangles, "
        f"{r['dynamic_geoms']} dynamic geoms, {r['rays']} rays, nthreads={r['nthreads']}, "
        f"scene build {r['build_ms']:.1f} ms",
        f"  {'':34s} {'median ms':>10s} {'p95 ms':>9s}",
    ]
    lines += [f"  {label:34s} {s['median_ms']:10.2f} {s['p95_ms']:9.2f}" for label, s in rows]
    a = r["agreement"]
    lines.append(
        f"  speed-up {r['speedup_vs_one_origin']:.1f}x vs one origin, "
        f"{r['speedup_vs_per_column']:.1f}x vs per column; {r['dynamic_columns_cast']} columns "
        f"cast against people; agreement with mj_multiRay: {a['same_hit_or_miss']:.4%} same "
        f"hit/miss, max |diff| {a['max_abs_diff_m'] * 1e3:.3f} mm"
    )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", action="append", help="MJCF scene file(s) to bench")
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--nthreads", type=int, default=1)
    args = parser.parse_args(argv)
    scenes = args.scene or [
        str(p) for p in (ASSETS / "scene_static.xml", ASSETS / "scene_dynamic.xml") if p.is_file()
    ]
    todo = [(Path(s).name, *_load(s)) for s in scenes] or [("synthetic 200-box hall",
                                                            *synthetic_hall())]  # fmt: skip
    for name, model, data in todo:
        print(format_table(name, bench_lidar(model, data, args.repeats, nthreads=args.nthreads)))


def _load(path: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_path(path)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


if __name__ == "__main__":
    main()
