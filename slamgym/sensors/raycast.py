"""Ray casting for the LiDAR: an Embree scene for the static world, MuJoCo for what moves.

Who is cast is decided by geom groups (``slamgym.constants``):

* group 0, the static world (boxes, planes, meshes): triangulated ONCE into an Open3D/Embree
  :class:`StaticScene` (``open3d.t.geometry.RaycastingScene``), ~4x faster than ``mj_multiRay``;
  its height fields (the uneven floor) are walked cell by cell instead
  (:mod:`slamgym.sensors.heightfield_cast`), the same triangles without a deep BVH;
* group 2, moving bodies (pedestrians): cast with MuJoCo's ``mj_multiRay`` against the poses in
  ``MjData`` by :class:`~slamgym.sensors.dynamic_caster.DynamicCaster`, after culling by the
  geoms' bounding spheres;
* groups 1 and 3, the robot: never cast, so the LiDAR cannot see its own robot.

:func:`mujoco_cast` is the plain reference (``mj_multiRay`` on the chosen groups) that the tests
use as the oracle and the benchmarks as the baseline.

Geoms MuJoCo's ray functions skip are skipped here too: a geom whose material (or, without a
material, whose rgba) has alpha 0 is invisible to rays. One difference remains: MuJoCo's planes
are one-sided (a ray from below misses) while the Embree quads are two-sided; a sensor never sits
below the floor, so scans agree.
"""

from __future__ import annotations

from collections.abc import Iterable

import mujoco
import numpy as np
import open3d as o3d

from slamgym.constants import GROUP_DYNAMIC, GROUP_ROBOT, GROUP_ROBOT_COLLISION, GROUP_STATIC
from slamgym.sensors.heightfield_cast import HeightFields

__all__ = [
    "PLANE_INFINITE_HALF_SIZE",
    "RaycastError",
    "StaticScene",
    "geom_label",
    "geomgroup_mask",
    "index_rows",
    "mujoco_cast",
    "static_triangles",
]

# Half-size (m) of the quad standing in for an infinite plane (MJCF plane size 0): far beyond any
# LiDAR range, small enough that float32 hits stay exact to well under a millimetre.
PLANE_INFINITE_HALF_SIZE = 1.0e4

MJ_MAXVAL = float(mujoco.mjMAXVAL)

# Box corners (sign pattern; index = 4*ix + 2*iy + iz) and its 12 triangles.
_BOX_SIGNS = np.array(
    [[sx, sy, sz] for sx in (-1.0, 1.0) for sy in (-1.0, 1.0) for sz in (-1.0, 1.0)]
)
_BOX_FACES = np.array(
    [
        [0, 1, 3], [0, 3, 2],  # x = -sx
        [4, 6, 7], [4, 7, 5],  # x = +sx
        [0, 4, 5], [0, 5, 1],  # y = -sy
        [2, 3, 7], [2, 7, 6],  # y = +sy
        [0, 2, 6], [0, 6, 4],  # z = -sz
        [1, 5, 7], [1, 7, 3],  # z = +sz
    ],
    dtype=np.int64,
)  # fmt: skip
_QUAD_SIGNS = np.array([[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]])
_QUAD_FACES = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64)


class RaycastError(ValueError):
    """The model cannot be ray-cast as asked (unsupported static geom, misplaced group...)."""


def geom_label(model: mujoco.MjModel, geom_id: int) -> str:
    name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, geom_id)
    body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, int(model.geom_bodyid[geom_id]))
    return f"geom {name or '<unnamed>'!r} (id {geom_id}, body {body or '<unnamed>'!r})"


def ray_visible(model: mujoco.MjModel) -> np.ndarray:
    """(ngeom,) bool: MuJoCo's ray functions skip geoms whose material / rgba alpha is 0."""
    alpha = model.geom_rgba[:, 3].copy()
    has_mat = model.geom_matid >= 0
    alpha[has_mat] = model.mat_rgba[model.geom_matid[has_mat], 3]
    return alpha != 0


def geomgroup_mask(groups: Iterable[int]) -> np.ndarray:
    """The ``geomgroup`` (6,) uint8 argument of MuJoCo's ray functions enabling ``groups`` only."""
    mask = np.zeros(mujoco.mjNGROUP, dtype=np.uint8)
    for g in groups:
        if not 0 <= int(g) < mujoco.mjNGROUP:
            raise RaycastError(f"geom group {g} out of range 0..{mujoco.mjNGROUP - 1}")
        mask[int(g)] = 1
    return mask


def static_triangles(
    model: mujoco.MjModel, data: mujoco.MjData, group: int = GROUP_STATIC, exclude=()
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Triangulate the ray-visible geoms of ``group`` in their current world pose.

    Geom ids in ``exclude`` are left out (NavigateEnv meets its floor analytically).
    ``data`` must hold the kinematics (call ``mj_forward`` first). Boxes give 12 triangles,
    planes a quad of their size (each zero half-size -> :data:`PLANE_INFINITE_HALF_SIZE`), meshes
    their own faces. Returns ``(vertices (V,3) float64, faces (F,3) int64, face_geom (F,) int)``.
    Raises :class:`RaycastError` naming the geom for any other type, and for a geom of the group
    on a body that can move (the scene is built once, so it would go stale). Height fields
    give their top surface (:func:`hfield_surface`).
    """
    visible = ray_visible(model)
    ids = np.flatnonzero((model.geom_group == group) & visible)
    ids = ids[~np.isin(ids, np.asarray(exclude, dtype=int))]
    verts: list[np.ndarray] = []
    faces: list[np.ndarray] = []
    owners: list[np.ndarray] = []
    n_verts = 0
    for g in ids:
        g = int(g)
        if model.body_weldid[model.geom_bodyid[g]] != 0:
            raise RaycastError(
                f"{geom_label(model, g)} is in the static group {group} but its body can move; "
                f"put moving geometry in group {GROUP_DYNAMIC} (cast by MuJoCo at every column)."
            )
        gtype = int(model.geom_type[g])
        pos = data.geom_xpos[g]
        mat = data.geom_xmat[g].reshape(3, 3)
        size = model.geom_size[g]
        if gtype == mujoco.mjtGeom.mjGEOM_BOX:
            local = _BOX_SIGNS * size
            tri = _BOX_FACES
        elif gtype == mujoco.mjtGeom.mjGEOM_PLANE:
            half = np.where(size[:2] > 0, size[:2], PLANE_INFINITE_HALF_SIZE)
            local = _QUAD_SIGNS * np.array([half[0], half[1], 0.0])
            tri = _QUAD_FACES
        elif gtype == mujoco.mjtGeom.mjGEOM_HFIELD:
            local, tri = hfield_surface(model, int(model.geom_dataid[g]))
        elif gtype == mujoco.mjtGeom.mjGEOM_MESH:
            mid = int(model.geom_dataid[g])
            va, vn = int(model.mesh_vertadr[mid]), int(model.mesh_vertnum[mid])
            fa, fn = int(model.mesh_faceadr[mid]), int(model.mesh_facenum[mid])
            local = model.mesh_vert[va : va + vn].astype(np.float64)
            tri = model.mesh_face[fa : fa + fn].astype(np.int64)
        else:
            type_name = mujoco.mjtGeom(gtype).name
            raise RaycastError(
                f"{geom_label(model, g)} of type {type_name} is in the static group {group}; "
                "the Embree scene supports box, plane, height field and mesh geoms only. Model "
                f"it as a box or a mesh, or move it to group {GROUP_DYNAMIC}."
            )
        verts.append(local @ mat.T + pos)
        faces.append(tri + n_verts)
        owners.append(np.full(len(tri), g))
        n_verts += len(local)
    if not verts:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), np.zeros(0, dtype=int)
    return np.concatenate(verts), np.concatenate(faces), np.concatenate(owners)


def hfield_surface(model: mujoco.MjModel, hid: int) -> tuple[np.ndarray, np.ndarray]:
    """Height field ``hid``'s top surface in its geom's frame: the grid's vertices (V, 3) and
    two triangles per cell split along the (x-, y-)-(x+, y+) diagonal, as MuJoCo's collision
    and ``mj_ray`` meet it. Its sides and base are left out: a ray from above never meets them
    before the top."""
    nrow, ncol = int(model.hfield_nrow[hid]), int(model.hfield_ncol[hid])
    sx, sy, sz, _ = model.hfield_size[hid]
    adr = int(model.hfield_adr[hid])
    z = model.hfield_data[adr : adr + nrow * ncol].astype(np.float64) * sz
    gx, gy = np.meshgrid(np.linspace(-sx, sx, ncol), np.linspace(-sy, sy, nrow))
    local = np.column_stack([gx.ravel(), gy.ravel(), z])
    r, c = np.meshgrid(np.arange(nrow - 1), np.arange(ncol - 1), indexing="ij")
    v00 = (r * ncol + c).ravel()
    v01, v10, v11 = v00 + 1, v00 + ncol, v00 + ncol + 1
    tri = np.concatenate([np.column_stack([v00, v01, v11]), np.column_stack([v00, v11, v10])])
    return local, tri.astype(np.int64)


class StaticScene:
    """The static world (geom group 0) as an Embree triangle scene, built once.

    ``cast(origins, directions)`` returns float64 distances, ``np.inf`` on a miss. The LiDAR's
    hot path uses :meth:`cast_rays` on its own preallocated float32 ray buffer (no copies).
    ``nthreads`` (default 1) is used for building and casting; 0 lets Open3D use every core.
    ``exclude``: geom ids to leave out.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        nthreads: int = 1,
        group: int = GROUP_STATIC,
        exclude=(),
    ) -> None:
        if int(nthreads) < 0:
            raise RaycastError(f"nthreads must be >= 0 (0 = all cores), got {nthreads}")
        self.nthreads = int(nthreads)
        # height fields (the uneven floor) are met cell by cell, not as Embree triangles
        ids = np.flatnonzero((model.geom_group == group) & ray_visible(model))
        ids = ids[~np.isin(ids, np.asarray(exclude, dtype=int))]
        fields = ids[model.geom_type[ids] == mujoco.mjtGeom.mjGEOM_HFIELD]
        vertices, faces, face_geom = static_triangles(
            model, data, group, tuple(exclude) + tuple(int(g) for g in fields)
        )
        self.n_triangles = len(faces)
        self.heightfields = HeightFields(model, data, fields)
        #: the geom of each face index a cast returns: Embree's triangles, then one per field
        self.face_geom = np.concatenate([face_geom, fields]).astype(int)
        self._scene: o3d.t.geometry.RaycastingScene | None = None
        if self.n_triangles:
            self._scene = o3d.t.geometry.RaycastingScene(nthreads=self.nthreads)
            self._scene.add_triangles(
                o3d.core.Tensor(np.ascontiguousarray(vertices, dtype=np.float32)),
                o3d.core.Tensor(np.ascontiguousarray(faces, dtype=np.uint32)),
            )

    def cast_rays(self, rays: np.ndarray) -> np.ndarray:
        """Hit distance (float32, inf on miss) of ``rays`` (..., 6) float32 C-contiguous.

        Each ray is ``[ox, oy, oz, dx, dy, dz]``; the distance is in units of ``|d|``.
        """
        _check_rays(rays)
        if self._scene is None:
            t = np.full(rays.shape[:-1], np.inf, dtype=np.float32)
        else:
            t = self._cast(rays)["t_hit"].numpy()
        self.heightfields.cast_distances(rays, t)
        return t

    def _cast(self, rays: np.ndarray) -> dict:
        return self._scene.cast_rays(o3d.core.Tensor.from_numpy(rays), nthreads=self.nthreads)

    def cast_rays_with_surface(self, rays: np.ndarray):
        """:meth:`cast_rays` and what was hit: ``(t, normals (..., 3) float32 world unit
        normals of the hit triangles, faces (...,) int64 triangle index, -1 on a miss)``;
        ``face_geom[faces]`` is the geom hit."""
        _check_rays(rays)
        if self._scene is None:
            t = np.full(rays.shape[:-1], np.inf, dtype=np.float32)
            normals = np.zeros(rays.shape[:-1] + (3,), np.float32)
            faces = np.full(t.shape, -1, dtype=np.int64)
        else:
            out = self._cast(rays)
            t = out["t_hit"].numpy()
            faces = out["primitive_ids"].numpy().astype(np.int64)
            faces[~np.isfinite(t)] = -1
            normals = out["primitive_normals"].numpy()
        self.heightfields.cast(rays, t, normals, faces, self.n_triangles)
        return t, normals, faces

    def cast(self, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
        """Distances (N,) float64 along unit ``directions`` (N,3) from ``origins`` (N,3) or (3,)."""
        directions = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
        rays = np.empty((len(directions), 6), dtype=np.float32)
        rays[:, :3] = np.asarray(origins, dtype=np.float64)
        rays[:, 3:] = directions
        return self.cast_rays(rays).astype(np.float64)


def _check_rays(rays: np.ndarray) -> None:
    if rays.dtype != np.float32 or not rays.flags.c_contiguous or rays.shape[-1] != 6:
        raise RaycastError(
            f"rays must be a C-contiguous float32 array of shape (..., 6), got "
            f"{rays.dtype} {rays.shape}"
        )


def mujoco_cast(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    origins: np.ndarray,
    directions: np.ndarray,
    groups: Iterable[int] = (GROUP_STATIC, GROUP_DYNAMIC),
    cutoff: float = MJ_MAXVAL,
) -> np.ndarray:
    """Reference cast with plain ``mj_multiRay``: distances (N,) float64, inf on a miss.

    ``origins`` is (3,) (one call for all rays) or (N,3) (one call per distinct origin).
    ``groups`` are the geom groups seen; the robot groups (1 and 3) are refused so a reference
    can never see its own robot.
    """
    groups = tuple(int(g) for g in groups)
    robot = {GROUP_ROBOT, GROUP_ROBOT_COLLISION} & set(groups)
    if robot:
        raise RaycastError(f"mujoco_cast must not see the robot groups {sorted(robot)}")
    mask = geomgroup_mask(groups)
    directions = np.ascontiguousarray(directions, dtype=np.float64).reshape(-1, 3)
    n = len(directions)
    origins = np.asarray(origins, dtype=np.float64)
    geomid = np.empty(n, dtype=np.int32)
    dist = np.empty(n, dtype=np.float64)
    cutoff = float(min(cutoff, MJ_MAXVAL))
    if origins.shape == (3,):
        mujoco.mj_multiRay(
            model, data, origins, directions.reshape(-1), mask, 1, -1, geomid, dist, None, n,
            cutoff,
        )  # fmt: skip
    else:
        origins = origins.reshape(-1, 3)
        if len(origins) != n:
            raise RaycastError(f"got {len(origins)} origins for {n} directions")
        unique, inverse = np.unique(origins, axis=0, return_inverse=True)
        inverse = inverse.reshape(-1)
        order = np.argsort(inverse, kind="stable")
        bounds = np.searchsorted(inverse[order], np.arange(len(unique) + 1))
        for u in range(len(unique)):
            idx = order[bounds[u] : bounds[u + 1]]
            k = len(idx)
            gid = np.empty(k, dtype=np.int32)
            dst = np.empty(k, dtype=np.float64)
            mujoco.mj_multiRay(
                model, data, np.ascontiguousarray(unique[u]),
                np.ascontiguousarray(directions[idx]).reshape(-1), mask, 1, -1, gid, dst, None,
                k, cutoff,
            )  # fmt: skip
            geomid[idx] = gid
            dist[idx] = dst
    return np.where(geomid >= 0, dist, np.inf)


def index_rows(ids) -> slice | np.ndarray:
    """``ids`` as a slice when they are consecutive (indexing then gives a view), else as an
    index array: for per-step reads and writes of a few rows of ``MjData`` arrays."""
    ids = np.asarray(ids, dtype=int)
    if len(ids) and np.array_equal(ids, np.arange(ids[0], ids[0] + len(ids))):
        return slice(int(ids[0]), int(ids[0]) + len(ids))
    return ids
