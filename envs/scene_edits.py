"""A scenario's scene rebuilt for its conditions (:mod:`slamgym.envs.conditions`), on MjSpec.

The scene file is read as an ``mujoco.MjSpec``, the geoms a condition sets are changed in it,
and the compiler derives everything else (bounding volumes, inertia, the LiDAR's triangles come
from the compiled model), so an edited scene is as consistent as a written one:

* ``ramp_angle``: the three ramp boxes placed for the slope (:func:`~slamgym.envs.scenarios.
  ramp_geometry.slabs`);
* ``corridor_length``: the walls' length and the buttresses along them;
* ``zone_friction``: the slippery zone's sliding friction;
* ``pedestrians``: walker bodies removed from the end, or added as copies of ``pedestrian_0``.
"""

from __future__ import annotations

import mujoco

from slamgym import constants as C
from slamgym.envs.scenarios import ScenarioSpec, corridor
from slamgym.envs.scenarios.ramp_geometry import slabs


def edit_scene(spec: mujoco.MjSpec, scenario: ScenarioSpec, conditions: dict) -> None:
    """Change ``spec`` (the scenario's scene, read from its file) in place for the checked
    ``conditions``; ``scenario`` is the conditioned spec."""
    if "ramp_angle" in conditions:
        for name, (pos, size, euler) in slabs(conditions["ramp_angle"]).items():
            g = _geom(spec, name)
            g.pos, g.size = list(pos), list(size)
            g.alt.euler = list(euler)
    if "corridor_length" in conditions:
        _corridor(spec, conditions["corridor_length"])
    if "zone_friction" in conditions:
        g = _geom(spec, scenario.extra["zone_geom"])
        g.friction[0] = conditions["zone_friction"]
    if "pedestrians" in conditions:
        _people(spec, scenario)


def _geom(spec: mujoco.MjSpec, name: str):
    g = spec.geom(name)
    if g is None:
        raise ValueError(f"the scene has no geom {name!r} for this condition")
    return g


def _corridor(spec: mujoco.MjSpec, length_m: float) -> None:
    for side in ("n", "s"):
        wall = _geom(spec, f"corridor_wall_{side}")
        wall.pos[0], wall.size[0] = 0.0, 0.5 * length_m
        for i, x in enumerate(corridor.buttresses(length_m)):
            _geom(spec, f"corridor_buttress_{side}_{i}").pos[0] = x


def _people(spec: mujoco.MjSpec, scenario: ScenarioSpec) -> None:
    """As many walker bodies as ``scenario`` has walkers: the last ones removed, or copies of
    ``pedestrian_0``'s geoms added at the new loops' first waypoints."""
    template = spec.body(f"{C.PEDESTRIAN_PREFIX}0")
    if template is None:
        raise ValueError(f"the scene has no body {C.PEDESTRIAN_PREFIX}0 to copy walkers from")
    shapes = [
        {
            "type": g.type, "size": list(g.size), "fromto": list(g.fromto), "pos": list(g.pos),
            "group": g.group, "contype": g.contype, "conaffinity": g.conaffinity,
            "material": g.material,
        }
        for g in template.geoms
    ]  # fmt: skip
    i = 0
    while (body := spec.body(f"{C.PEDESTRIAN_PREFIX}{i}")) is not None:
        if i >= len(scenario.pedestrians):
            spec.delete(body)
        i += 1
    for k in range(i, len(scenario.pedestrians)):
        x, y = scenario.pedestrians[k].waypoints[0]
        body = spec.worldbody.add_body(name=f"{C.PEDESTRIAN_PREFIX}{k}", mocap=True, pos=[x, y, 0])
        for j, shape in enumerate(shapes):
            part = "body" if j == 0 else "head"
            body.add_geom(name=f"{C.PEDESTRIAN_PREFIX}{k}_{part}", **shape)


def flat_model(scenario: ScenarioSpec, conditions: dict) -> mujoco.MjModel:
    """The conditioned scene compiled with its flat floor (the scene file's model when
    ``conditions`` is empty): what free space and route clearance are computed on."""
    from slamgym.paths import asset_path

    path = str(asset_path(scenario.scene))
    if not conditions:
        return mujoco.MjModel.from_xml_path(path)
    spec = mujoco.MjSpec.from_file(path)
    edit_scene(spec, scenario, conditions)
    return spec.compile()
