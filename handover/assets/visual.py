"""Optional visual layers: the menagerie render meshes over the physics layers (git-ignored).

``visual/<robot>.usdc`` sublayers ``../<robot>.usda`` and adds each visual mesh geom as a
``UsdGeom.Mesh`` (no collision API) under the body prim that carries it, so opening the visual
layer gives physics plus looks. Only mesh visuals exist in the three menagerie models.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
from pxr import Gf, Usd, UsdGeom, Vt

from handover.assets.usd_writer import body_hosts, compose_pose


def _rgba(m: mujoco.MjModel, g: int) -> np.ndarray:
    return m.mat_rgba[m.geom_matid[g]] if m.geom_matid[g] >= 0 else m.geom_rgba[g]


def write_visual_layer(m: mujoco.MjModel, name: str, path: Path) -> None:
    """Write ``path`` (a ``.usdc``) holding the visual meshes of robot ``name`` over its physics layer."""
    path.parent.mkdir(parents=True, exist_ok=True)
    stage = Usd.Stage.CreateNew(str(path))
    stage.GetRootLayer().subLayerPaths.append(f"../{name}.usda")
    host, pose = body_hosts(m)
    counters: dict[int, int] = {}
    for g in range(m.ngeom):
        b = m.geom_bodyid[g]
        if m.geom_contype[g] or m.geom_conaffinity[g] or m.geom_type[g] != mujoco.mjtGeom.mjGEOM_MESH:
            continue
        h = host[b]
        body_path = f"/{name}/{m.body(h).name}"
        k = counters.get(h, 0)
        counters[h] = k + 1
        pos, quat = compose_pose(*pose[b], m.geom_pos[g], m.geom_quat[g])
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, quat)
        mesh_id = m.geom_dataid[g]
        v0, nv = m.mesh_vertadr[mesh_id], m.mesh_vertnum[mesh_id]
        f0, nf = m.mesh_faceadr[mesh_id], m.mesh_facenum[mesh_id]
        verts = m.mesh_vert[v0 : v0 + nv].astype(np.float64) @ rot.reshape(3, 3).T + pos
        mesh = UsdGeom.Mesh.Define(stage, f"{body_path}/visual_{k}")
        mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(verts.astype(np.float32)))
        mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(nf, 3, dtype=np.int32)))
        mesh.CreateFaceVertexIndicesAttr(
            Vt.IntArray.FromNumpy(m.mesh_face[f0 : f0 + nf].ravel().astype(np.int32))
        )
        mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
        rgba = _rgba(m, g)
        mesh.CreateDisplayColorAttr([Gf.Vec3f(*map(float, rgba[:3]))])
        mesh.CreateDisplayOpacityAttr([float(rgba[3])])
    stage.GetRootLayer().Save()
