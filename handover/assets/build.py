"""Build the committed USD layers under ``assets_usd/`` and locate them."""

from __future__ import annotations

from pathlib import Path

from handover.assets.compose import compose_robot
from handover.assets.objects import OBJECTS, check_object, object_stage
from handover.assets.robots import HAND_MODEL, ROBOTS
from handover.assets.usd_writer import robot_stage

ASSETS_DIR = Path(__file__).resolve().parents[2] / "assets_usd"
"""The committed layers (repository root ``assets_usd/``)."""


def schema_resolvers() -> list:
    """Schema resolvers the layers are written for and tested with: pass them to ``add_usd``.

    MuJoCo's (``mjc:*``) first, then Newton's. Without :class:`~newton.usd.SchemaResolverMjc`
    Newton drops the joint armature and MuJoCo's default joint-limit softness (``MjcJointAPI``).
    The builder needs ``SolverMuJoCo.register_custom_attributes`` first.
    """
    from newton.usd import SchemaResolverMjc, SchemaResolverNewton

    return [SchemaResolverMjc(), SchemaResolverNewton()]


def robot_usd_path(name: str, assets_dir: Path = ASSETS_DIR) -> Path:
    """Physics layer of robot ``name`` ("giver" or "receiver")."""
    if name not in ROBOTS:
        raise ValueError(f"unknown robot {name!r}; expected one of: {', '.join(ROBOTS)}")
    return assets_dir / f"{name}.usda"


def object_usd_path(name: str, assets_dir: Path = ASSETS_DIR) -> Path:
    """Layer of object ``name`` (one of :data:`~handover.assets.objects.OBJECTS`)."""
    check_object(name)
    return assets_dir / "objects" / f"{name}.usda"


def _write_text(stage, path: Path) -> Path:
    # ExportToString carries no timestamps and orders prims/properties as authored: byte-stable.
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(stage.GetRootLayer().ExportToString(), encoding="utf-8", newline="\n")
    return path


def notice_text() -> str:
    """Licences and provenance of the converted models (full licence texts, as BSD requires)."""
    import mujoco_menagerie

    parts = [
        "Physics layers in this folder are converted from MuJoCo Menagerie models\n"
        f"(mujoco-menagerie registry commit {mujoco_menagerie.commit()})\n"
        "by `python -m handover.assets build`; see docs/assets.md.\n"
    ]
    models = {}
    for robot in ROBOTS.values():
        models.setdefault(robot.arm_model, []).append(f"{robot.name}.usda")
    models[HAND_MODEL] = [f"{r}.usda" for r in ROBOTS]
    for model, used_by in models.items():
        meta = mujoco_menagerie.get(model)
        licence = (Path(meta.path()) / "LICENSE").read_text(encoding="utf-8")
        parts.append(
            f"\n{'=' * 78}\n{meta.display_name} (menagerie `{model}`, {meta.license}), used in "
            f"{', '.join(used_by)}\n{'=' * 78}\n\n{licence.strip()}\n"
        )
    parts.append("\nobjects/*.usda are written by this project (its own licence applies).\n")
    return "".join(parts)


def build(out_dir: Path = ASSETS_DIR, *, visual: bool = False) -> list[Path]:
    """Write the robot and object layers and ``NOTICE`` into ``out_dir``; with ``visual``, also
    ``visual/<robot>.usdc`` render layers. Returns the written paths."""
    out_dir = Path(out_dir)
    written = []
    for name, robot in ROBOTS.items():
        model = compose_robot(robot).compile()
        written.append(_write_text(robot_stage(model, name), robot_usd_path(name, out_dir)))
        if visual:
            from handover.assets.visual import write_visual_layer

            path = out_dir / "visual" / f"{name}.usdc"
            write_visual_layer(model, name, path)
            written.append(path)
    for name in OBJECTS:
        written.append(_write_text(object_stage(name), object_usd_path(name, out_dir)))
    notice = out_dir / "NOTICE"
    notice.write_text(notice_text(), encoding="utf-8", newline="\n")
    written.append(notice)
    return written
