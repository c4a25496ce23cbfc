"""The four handover objects (TASK.md §7): the one place their shapes and sizes live."""

from __future__ import annotations

from types import MappingProxyType

from pxr import Usd, UsdPhysics

from handover.assets.geometry import box_inertia, cylinder_inertia
from handover.assets.usd_writer import (
    MJC_DEFAULT_FRICTION,
    collision_prim,
    new_stage,
    physics_material,
    set_mass,
)

OBJECT_MASS = 0.25e-3
"""Default object mass [kg] (the authors' code: 0.25 g). A realistic mass is a scene option."""

OBJECT_PRIM = "object"
"""Name of the rigid body prim in every object layer (also the default prim)."""

OBJECTS = MappingProxyType(
    {
        "prism": MappingProxyType({"shape": "box", "size": (0.035, 0.035, 0.45)}),
        "short_prism": MappingProxyType({"shape": "box", "size": (0.035, 0.035, 0.35)}),
        "cylinder": MappingProxyType({"shape": "cylinder", "radius": 0.019, "length": 0.45}),
        "short_cylinder": MappingProxyType({"shape": "cylinder", "radius": 0.019, "length": 0.35}),
    }
)
"""Object name -> shape. Boxes: full extents ``size`` (x, y, z) [m]; cylinders: ``radius`` and
``length`` [m]. The long axis is the body's local z; the origin is the centre of the shape."""


def object_length(name: str) -> float:
    """Extent of object ``name`` along its long axis (local z) [m]."""
    check_object(name)
    spec = OBJECTS[name]
    return spec["size"][2] if spec["shape"] == "box" else spec["length"]


def check_object(name: str) -> None:
    """Raise ``ValueError`` naming the allowed objects if ``name`` is not one of them."""
    if name not in OBJECTS:
        raise ValueError(f"unknown object {name!r}; expected one of: {', '.join(OBJECTS)}")


def object_stage(name: str) -> Usd.Stage:
    """Free rigid body of mass :data:`OBJECT_MASS` with one box/cylinder collider."""
    check_object(name)
    spec = OBJECTS[name]
    stage, body = new_stage(OBJECT_PRIM)
    UsdPhysics.RigidBodyAPI.Apply(body)
    material = physics_material(stage, body.GetPath(), MJC_DEFAULT_FRICTION, {})
    collider = body.GetPath().AppendChild("collision")
    if spec["shape"] == "box":
        collision_prim(stage, collider, "box", [0.5 * s for s in spec["size"]], material)
        inertia = box_inertia(OBJECT_MASS, spec["size"])
    else:
        collision_prim(stage, collider, "cylinder", (spec["radius"], 0.5 * spec["length"]), material)
        inertia = cylinder_inertia(OBJECT_MASS, spec["radius"], spec["length"])
    set_mass(body, OBJECT_MASS, (0.0, 0.0, 0.0), inertia, (1.0, 0.0, 0.0, 0.0))
    return stage
