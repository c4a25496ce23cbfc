"""Compose each robot (menagerie arm + Allegro hand on its flange) as one MuJoCo model.

The result is the *source* of the USD physics layers: ``handover.assets.usd_writer`` converts it,
and the equivalence tests load both into Newton and compare them.
"""

from __future__ import annotations

from pathlib import Path

import mujoco

from handover.assets.robots import (
    HAND_ENTRY,
    HAND_MODEL,
    HAND_PREFIX,
    MAX_HULL_VERTICES,
    PALM_BODY,
    RobotSpec,
)


def menagerie_xml(model: str, entry: str) -> Path:
    """Path of a menagerie MJCF, resolved through ``mujoco-menagerie`` (honours ``MENAGERIE_ROOT``)."""
    import mujoco_menagerie

    return Path(mujoco_menagerie.get(model).path()) / f"{entry}.xml"


def _load_with_absolute_meshes(xml: Path) -> mujoco.MjSpec:
    # Arm and hand keep their meshes in different folders: make every file path absolute so the
    # composed spec (and its XML) resolves them regardless of meshdir.
    spec = mujoco.MjSpec.from_file(str(xml))
    mesh_dir = xml.parent / (spec.meshdir or "")
    for mesh in spec.meshes:
        mesh.file = str((mesh_dir / mesh.file).resolve())
    spec.meshdir = ""
    return spec


def compose_robot(robot: RobotSpec) -> mujoco.MjSpec:
    """Return the arm with the left Allegro hand mounted on its flange, gravity compensated.

    Keyframes are dropped (home poses live in ``conf/``), the hand's free joint is removed,
    every body gets ``gravcomp = 1`` because the paper disables gravity on both robots, and every
    mesh collides as a convex hull of at most :data:`MAX_HULL_VERTICES` vertices.
    """
    arm = _load_with_absolute_meshes(menagerie_xml(robot.arm_model, robot.arm_entry))
    hand = _load_with_absolute_meshes(menagerie_xml(HAND_MODEL, HAND_ENTRY))
    palm = hand.body(PALM_BODY)
    for joint in list(palm.joints):
        hand.delete(joint)
    palm.pos = list(robot.hand_mount_pos)
    palm.quat = list(robot.hand_mount_quat)
    # Solver options come from conf/sim; align them only to keep attach() from warning.
    arm.option.cone, arm.option.impratio = hand.option.cone, hand.option.impratio
    arm.site(robot.flange_site).attach_body(palm, HAND_PREFIX, "")
    for key in list(arm.keys):
        arm.delete(key)
    arm.modelname = robot.name
    for body in arm.bodies:
        body.gravcomp = 1.0
    for mesh in arm.meshes:  # one collision hull budget for MuJoCo, Newton's importers and the USD
        mesh.maxhullvert = MAX_HULL_VERTICES
    return arm


def composed_xml(robot: RobotSpec) -> str:
    """MJCF text of :func:`compose_robot` (mesh paths absolute, loadable by Newton's importer)."""
    spec = compose_robot(robot)
    spec.compile()
    return spec.to_xml()
