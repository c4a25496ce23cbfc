"""USD animation of evaluated worlds: time-sampled body transforms over the committed asset layers.

:class:`BodyRecorder` keeps the body poses (``body_q``) of the first worlds at every control step at
which the world is in an evaluated episode, and :meth:`BodyRecorder.write` turns them into
``recording.usdc``, which usdview or Omniverse plays:

- ``assets/``: copies of the layers the scene was built from (``giver.usda``, ``receiver.usda``,
  ``objects/<object>.usda`` and, where built, the ``visual/<robot>.usdc`` render layers), so the
  recording moves with its directory;
- ``/World/env_<k>``: one Xform per recorded world, ``SPACING`` apart along y (the simulated worlds
  overlap), referencing the giver, receiver and object layers; each body prim gets time-sampled
  ``xformOp:translate`` / ``xformOp:orient`` such that its world transform is the simulated pose;
- time code = control step since the evaluation's reset (``timeCodesPerSecond`` = 1 / control dt).
  A world's step at which an episode ended already shows the next episode's reset state (the env
  resets inside ``step``); after its last evaluated episode a world keeps its last pose.

Colliders are ``guide`` prims in the physics layers (hidden by default); where a layer has no render
meshes (the object, and the robots without ``visual/`` layers) they are made renderable here.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import torch

from handover.assets import ASSETS_DIR

SPACING = 2.5
"""[m] between recorded worlds along y."""
ROBOTS = ("giver", "receiver")
FILE_NAME = "recording.usdc"


def body_prim_paths(labels: list[str], bodies_per_world: int) -> list[str]:
    """Prim path of each body of world 0 below its world's prim: the scene's body labels are the layers'
    prim paths (``/giver/hand/palm``, ``/object``), without the leading ``/``."""
    return [label.lstrip("/") for label in labels[:bodies_per_world]]


class BodyRecorder:
    """Body poses of worlds ``0..worlds-1`` per control step, kept on the host.

    Args:
        scene: The :class:`handover.sim.scene.HandoverScene` (its body labels name the prims).
        worlds: How many worlds to record, from world 0.
    """

    def __init__(self, scene, worlds: int) -> None:
        self.worlds = worlds
        self.paths = body_prim_paths(list(scene.model.body_label), scene.bodies_per_world)
        self.frames: list[tuple[int, np.ndarray, np.ndarray]] = []
        """(step, body_q (worlds, bodies, 7) p + q xyzw, recorded (worlds,) bool) per added step."""

    def add(self, step: int, body_q: torch.Tensor, measured: torch.Tensor) -> None:
        """Keep step ``step``'s poses of the recorded worlds that ``measured`` marks (in an evaluated episode)."""
        mask = measured[: self.worlds].cpu().numpy()
        if mask.any():
            self.frames.append((step, body_q[: self.worlds].cpu().numpy().astype(np.float64), mask))

    def write(self, directory: Path, object_name: str, control_dt: float, episode_records: list[dict]) -> Path:
        """Write ``directory/recording.usdc`` (and ``directory/assets/``); returns the file's path."""
        from pxr import Gf, Usd, UsdGeom, Vt

        path = directory / FILE_NAME
        if directory.exists():
            raise FileExistsError(f"{directory} exists; a recording is written into a new directory")
        layers = _copy_layers(directory / "assets", object_name)
        stage = Usd.Stage.CreateNew(str(path))
        UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
        UsdGeom.SetStageMetersPerUnit(stage, 1.0)
        stage.SetTimeCodesPerSecond(1.0 / control_dt)
        stage.SetFramesPerSecond(1.0 / control_dt)
        stage.SetStartTimeCode(self.frames[0][0] if self.frames else 0)
        stage.SetEndTimeCode(self.frames[-1][0] if self.frames else 0)
        root = UsdGeom.Xform.Define(stage, "/World").GetPrim()
        stage.SetDefaultPrim(root)
        cache = UsdGeom.XformCache()
        for k in range(self.worlds):
            env = UsdGeom.Xform.Define(stage, f"/World/env_{k}")
            env.AddTranslateOp().Set(Gf.Vec3d(0.0, SPACING * k, 0.0))
            outcomes = [r["outcome"] for r in episode_records if r["world"] == k]
            env.GetPrim().SetCustomDataByKey("episode_outcomes", Vt.StringArray(outcomes))
            for name, (layer, prim_path, has_meshes) in layers.items():
                part = stage.DefinePrim(f"/World/env_{k}/{name}")
                part.GetReferences().AddReference(f"./assets/{layer}", prim_path)
                if not has_meshes:
                    _make_colliders_renderable(part)
            offset = np.array([0.0, SPACING * k, 0.0])
            for b, rel_path in enumerate(self.paths):
                prim = stage.GetPrimAtPath(f"/World/env_{k}/{rel_path}")
                parent = cache.GetLocalToWorldTransform(prim.GetParent())  # static: no body is below a body
                _write_body(prim, parent, offset, [(step, q[k, b]) for step, q, mask in self.frames if mask[k]])
        stage.GetRootLayer().Save()
        return path


def _copy_layers(target: Path, object_name: str) -> dict[str, tuple[str, str, bool]]:
    """Copy the scene's layers under ``target``; returns ``{part: (layer path, prim path, has render meshes)}``."""
    target.mkdir(parents=True)
    parts = {}
    for robot in ROBOTS:
        shutil.copy2(ASSETS_DIR / f"{robot}.usda", target / f"{robot}.usda")
        visual = ASSETS_DIR / "visual" / f"{robot}.usdc"
        if visual.exists():  # git-ignored render layer; it sublayers ../<robot>.usda
            (target / "visual").mkdir(exist_ok=True)
            shutil.copy2(visual, target / "visual" / visual.name)
            parts[robot] = (f"visual/{visual.name}", f"/{robot}", True)
        else:
            parts[robot] = (f"{robot}.usda", f"/{robot}", False)
    (target / "objects").mkdir()
    shutil.copy2(ASSETS_DIR / "objects" / f"{object_name}.usda", target / "objects" / f"{object_name}.usda")
    parts["object"] = (f"objects/{object_name}.usda", "/object", False)
    return parts


def _make_colliders_renderable(part) -> None:
    from pxr import Usd, UsdGeom

    for prim in Usd.PrimRange(part):
        if prim.IsA(UsdGeom.Gprim) and UsdGeom.Imageable(prim).GetPurposeAttr().Get() == UsdGeom.Tokens.guide:
            UsdGeom.Imageable(prim).GetPurposeAttr().Set(UsdGeom.Tokens.default_)


def _write_body(prim, parent, offset: np.ndarray, samples: list[tuple[int, np.ndarray]]) -> None:
    """Time-sample ``prim``'s local translate and orient so that its world pose is ``offset`` + each pose."""
    from pxr import Gf, UsdGeom

    xform = UsdGeom.Xformable(prim)
    xform.ClearXformOpOrder()  # the layer's rest pose ops are replaced by the recorded ones
    translate = xform.AddTranslateOp(UsdGeom.XformOp.PrecisionDouble)
    orient = xform.AddOrientOp(UsdGeom.XformOp.PrecisionDouble)
    to_local = parent.GetInverse()
    for step, q in samples:
        x, y, z, w = q[3:]
        world = Gf.Matrix4d().SetTransform(Gf.Rotation(Gf.Quatd(w, x, y, z)), Gf.Vec3d(*(q[:3] + offset)))
        local = world * to_local  # USD composes row vectors: local * parent = world
        translate.Set(local.ExtractTranslation(), step)
        orient.Set(Gf.Quatd(local.ExtractRotationQuat()), step)
