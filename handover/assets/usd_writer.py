"""Write a compiled MuJoCo robot as a UsdPhysics articulation (the committed physics layer).

The source is the compiled ``mujoco.MjModel`` of :func:`handover.assets.compose.compose_robot`,
so class defaults, mesh-derived inertias and the hand mount are already resolved. Layout of the
written stage (see ``docs/assets.md``)::

    /<robot>                      Xform, PhysicsArticulationRootAPI, self collisions off
    /<robot>/<body>               one flat rigid body per MuJoCo body, posed at qpos0 (world frame)
    /<robot>/<body>/geom_<k>      collision shapes (k counts collision geoms of the body)
    /<robot>/<body>/<site>        MuJoCo sites (MjcSiteAPI), non-colliding frames
    /<robot>/<joint>              revolute joints (drive, limits, armature ...), fixed joints
    /<robot>/physics_materials    one physics material per distinct MJCF friction triple

MJCF names such as ``hand/palm`` become the nested path ``/<robot>/hand/palm`` (``hand`` is a
plain Xform), so Newton labels end in the MuJoCo name. Units: SI, except where UsdPhysics
prescribes degrees (revolute limits; drive gains per degree).
"""

from __future__ import annotations

import math

import mujoco
import newton_usd_schemas  # noqa: F401  (registers the Newton schemas: output must not depend on import order)
import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, UsdPhysics, UsdShade

from handover.assets.geometry import mesh_hull

DEG = math.pi / 180.0
MJC_DEFAULT_FRICTION = (1.0, 0.005, 0.0001)
"""MuJoCo's default geom friction (sliding, torsional, rolling)."""

_SOLREF_DEFAULT = (0.02, 1.0)
_SOLIMP_DEFAULT = (0.9, 0.95, 0.001, 0.5, 2.0)


def new_stage(default_prim: str) -> tuple[Usd.Stage, Usd.Prim]:
    """An in-memory Z-up, metre/kilogram stage with one root Xform as its default prim."""
    stage = Usd.Stage.CreateInMemory()
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    UsdPhysics.SetStageKilogramsPerUnit(stage, 1.0)
    root = UsdGeom.Xform.Define(stage, f"/{default_prim}").GetPrim()
    stage.SetDefaultPrim(root)
    return stage, root


def set_pose(prim: Usd.Prim, pos, quat_wxyz, scale=None) -> None:
    """Author translate/orient(/scale) ops in double precision; identity parts are skipped."""
    xf = UsdGeom.Xformable(prim)
    if np.any(np.asarray(pos) != 0.0):
        xf.AddTranslateOp(UsdGeom.XformOp.PrecisionDouble).Set(Gf.Vec3d(*map(float, pos)))
    w, x, y, z = map(float, quat_wxyz)
    if (w, x, y, z) != (1.0, 0.0, 0.0, 0.0):
        xf.AddOrientOp(UsdGeom.XformOp.PrecisionDouble).Set(Gf.Quatd(w, x, y, z))
    if scale is not None:
        xf.AddScaleOp(UsdGeom.XformOp.PrecisionDouble).Set(Gf.Vec3d(*map(float, scale)))


def _float_attr(prim: Usd.Prim, name: str, value: float) -> None:
    prim.CreateAttribute(name, Sdf.ValueTypeNames.Float).Set(float(value))


def set_mass(prim: Usd.Prim, mass: float, com, inertia_diag, principal_wxyz) -> None:
    """MassAPI: mass [kg], centre of mass [m] in the body frame, principal inertia [kg m^2]."""
    api = UsdPhysics.MassAPI.Apply(prim)
    api.CreateMassAttr(float(mass))
    api.CreateCenterOfMassAttr(Gf.Vec3f(*map(float, com)))
    api.CreateDiagonalInertiaAttr(Gf.Vec3f(*map(float, inertia_diag)))
    w, x, y, z = map(float, principal_wxyz)
    api.CreatePrincipalAxesAttr(Gf.Quatf(w, x, y, z))


def physics_material(stage: Usd.Stage, parent: Sdf.Path, friction, cache: dict) -> UsdShade.Material:
    """One material per distinct MuJoCo friction triple (sliding, torsional, rolling)."""
    key = tuple(float(f) for f in friction)
    if key not in cache:
        scope = UsdGeom.Scope.Define(stage, parent.AppendChild("physics_materials")).GetPath()
        path = scope.AppendChild(f"material_{len(cache)}")
        material = UsdShade.Material.Define(stage, path)
        api = UsdPhysics.MaterialAPI.Apply(material.GetPrim())
        api.CreateStaticFrictionAttr(key[0])
        api.CreateDynamicFrictionAttr(key[0])
        api.CreateRestitutionAttr(0.0)
        _float_attr(material.GetPrim(), "mjc:torsionalfriction", key[1])
        _float_attr(material.GetPrim(), "mjc:rollingfriction", key[2])
        cache[key] = material
    return cache[key]


def collision_prim(
    stage: Usd.Stage,
    path: Sdf.Path,
    kind: str,
    size,
    material,
    pos=(0.0, 0.0, 0.0),
    quat=(1.0, 0.0, 0.0, 0.0),
) -> Usd.Prim:
    """A collider at ``pos``/``quat`` (w, x, y, z) in its body: ``box`` (half extents [m], authored
    as the scale of a size-2 cube), ``sphere`` (radius), ``capsule``/``cylinder`` (radius, half
    length, along local z) or ``hull`` (``size`` = (vertices (V, 3), triangles (F, 3)))."""
    if kind == "box":
        prim = UsdGeom.Cube.Define(stage, path).GetPrim()
        prim.GetAttribute("size").Set(2.0)
    elif kind == "sphere":
        prim = UsdGeom.Sphere.Define(stage, path).GetPrim()
        prim.GetAttribute("radius").Set(float(size[0]))
    elif kind in ("capsule", "cylinder"):
        geom = (UsdGeom.Capsule if kind == "capsule" else UsdGeom.Cylinder).Define(stage, path)
        geom.CreateAxisAttr(UsdGeom.Tokens.z)
        geom.CreateRadiusAttr(float(size[0]))
        geom.CreateHeightAttr(2.0 * float(size[1]))
        prim = geom.GetPrim()
    elif kind == "hull":
        vertices, faces = size
        mesh = UsdGeom.Mesh.Define(stage, path)
        mesh.CreatePointsAttr([Gf.Vec3f(*map(float, v)) for v in vertices])
        mesh.CreateFaceVertexCountsAttr([3] * len(faces))
        mesh.CreateFaceVertexIndicesAttr([int(i) for i in np.asarray(faces).ravel()])
        mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
        prim = mesh.GetPrim()
        UsdPhysics.MeshCollisionAPI.Apply(prim).CreateApproximationAttr(UsdPhysics.Tokens.convexHull)
        # Already a hull within the vertex budget: no further reduction on import (-1: no limit).
        prim.CreateAttribute("mjc:maxhullvert", Sdf.ValueTypeNames.Int).Set(-1)
    else:
        raise ValueError(f"unsupported collider kind {kind!r}")
    set_pose(prim, pos, quat, size if kind == "box" else None)
    UsdGeom.Imageable(prim).CreatePurposeAttr(UsdGeom.Tokens.guide)  # colliders are not render geometry
    UsdPhysics.CollisionAPI.Apply(prim)
    UsdShade.MaterialBindingAPI.Apply(prim).Bind(material, UsdShade.Tokens.weakerThanDescendants, "physics")
    return prim


def _axis_frame(axis) -> tuple[str, tuple[float, float, float, float]]:
    """UsdPhysics axis token and joint-frame rotation (w, x, y, z) that realise a unit axis."""
    axis = np.asarray(axis, dtype=float)
    for k, token in enumerate("XYZ"):
        if abs(axis[k] - 1.0) < 1e-12:
            return token, (1.0, 0.0, 0.0, 0.0)
        if abs(axis[k] + 1.0) < 1e-12:  # half turn about the next principal axis flips the sign
            flip = [0.0, 0.0, 0.0]
            flip[(k + 1) % 3] = 1.0
            return token, (0.0, *flip)
    raise NotImplementedError(f"joint axis {axis} is not a principal axis")


def _quat_mul(a, b) -> np.ndarray:
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, np.asarray(a, float), np.asarray(b, float))
    return out


def _check_defaults(m: mujoco.MjModel, g: int) -> None:
    # The layer carries only what these robots use; refuse silently dropping anything else.
    name = m.geom(g).name or f"geom {g}"
    if m.geom_condim[g] != 3 or m.geom_priority[g] != 0 or m.geom_solmix[g] != 1.0:
        raise NotImplementedError(f"{name}: non-default condim/priority/solmix")
    if not np.allclose(m.geom_solref[g], _SOLREF_DEFAULT) or not np.allclose(
        m.geom_solimp[g], _SOLIMP_DEFAULT
    ):
        raise NotImplementedError(f"{name}: non-default solref/solimp")
    if (m.geom_contype[g], m.geom_conaffinity[g]) != (1, 1):
        raise NotImplementedError(f"{name}: contype/conaffinity other than 1/1")


def _actuator_drives(m: mujoco.MjModel) -> dict[int, tuple[float, float, float]]:
    """Joint id -> (kp [N m/rad], kv [N m s/rad], max force [N m]) of position-shaped actuators."""
    drives = {}
    for a in range(m.nu):
        kp, bias = m.actuator_gainprm[a, 0], m.actuator_biasprm[a, :3]
        if (
            m.actuator_trntype[a] != mujoco.mjtTrn.mjTRN_JOINT
            or m.actuator_dyntype[a] != mujoco.mjtDyn.mjDYN_NONE
            or m.actuator_gaintype[a] != mujoco.mjtGain.mjGAIN_FIXED
            or m.actuator_biastype[a] != mujoco.mjtBias.mjBIAS_AFFINE
            or not np.allclose(m.actuator_gear[a], [1, 0, 0, 0, 0, 0])
            or kp <= 0.0 or bias[0] != 0.0 or bias[1] != -kp or bias[2] > 0.0
        ):  # fmt: skip
            raise NotImplementedError(f"actuator {m.actuator(a).name} is not a joint PD position servo")
        fmax = float(np.max(np.abs(m.actuator_forcerange[a]))) if m.actuator_forcelimited[a] else math.inf
        drives[int(m.actuator_trnid[a, 0])] = (float(kp), float(-bias[2]), fmax)
    return drives


def compose_pose(pa, qa, pb, qb) -> tuple[np.ndarray, np.ndarray]:
    """(pa, qa) * (pb, qb) for poses given as position and (w, x, y, z) quaternion."""
    p = np.zeros(3)
    mujoco.mju_rotVecQuat(p, np.asarray(pb, float), np.asarray(qa, float))
    return p + pa, _quat_mul(qa, qb)


def body_hosts(m: mujoco.MjModel) -> tuple[list[int], list[tuple[np.ndarray, np.ndarray]]]:
    """Per body: the body that carries it in USD and its pose in that body's frame.

    UsdPhysics has no massless rigid bodies (a zero MassAPI mass means "compute it"), so a
    massless welded body (the UR5e's ``base`` and flange ``attachment``) is folded into its
    parent: its shapes and sites move there, its children are welded to the parent.
    """
    host, pose = [0], [(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))]
    for b in range(1, m.nbody):
        p = m.body_parentid[b]
        rel = compose_pose(*pose[p], m.body_pos[b], m.body_quat[b])
        if m.body_mass[b] == 0.0 and m.body_jntnum[b] == 0:
            host.append(host[p])
            pose.append(rel)
        else:
            host.append(b)
            pose.append((np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0])))
    return host, pose


def _write_joint(stage, root: Sdf.Path, m, body: int, parent_pose, parent: int, drives) -> None:
    """Joint of ``body`` to its USD parent ``parent`` (0: world); ``parent_pose`` is the body's
    qpos0 pose in that parent's frame."""
    if m.body_jntnum[body] == 0:  # welded: Newton's MJCF importer names these "<body>_joint"
        joint = UsdPhysics.FixedJoint.Define(stage, root.AppendPath(m.body(body).name + "_joint"))
        anchor, rot = np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0])
    else:
        j = int(m.body_jntadr[body])
        if (
            m.body_jntnum[body] != 1
            or m.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE
            or m.qpos0[m.jnt_qposadr[j]]
        ):
            raise NotImplementedError(f"body {m.body(body).name}: only one hinge with ref 0 is supported")
        joint = UsdPhysics.RevoluteJoint.Define(stage, root.AppendPath(m.joint(j).name))
        token, rot = _axis_frame(m.jnt_axis[j])
        anchor = m.jnt_pos[j]
        joint.CreateAxisAttr(token)
        if m.jnt_limited[j]:
            joint.CreateLowerLimitAttr(float(m.jnt_range[j, 0] / DEG))
            joint.CreateUpperLimitAttr(float(m.jnt_range[j, 1] / DEG))
        prim = joint.GetPrim()
        prim.AddAppliedSchema("MjcJointAPI")  # keeps MuJoCo's default limit solref on import
        dof = m.jnt_dofadr[j]
        _float_attr(prim, "mjc:armature", m.dof_armature[dof])
        _float_attr(prim, "mjc:damping", m.dof_damping[dof])
        _float_attr(prim, "mjc:frictionloss", m.dof_frictionloss[dof])
        if m.jnt_actfrclimited[j]:
            raise NotImplementedError(f"joint {m.joint(j).name}: actuatorfrcrange")
        if j in drives:
            kp, kv, fmax = drives[j]
            drive = UsdPhysics.DriveAPI.Apply(prim, UsdPhysics.Tokens.angular)
            drive.CreateTypeAttr(UsdPhysics.Tokens.force)
            drive.CreateTargetPositionAttr(0.0)
            drive.CreateStiffnessAttr(kp * DEG)  # UsdPhysics angular gains are per degree
            drive.CreateDampingAttr(kv * DEG)
            if math.isfinite(fmax):
                drive.CreateMaxForceAttr(fmax)
    pos0, rot0 = compose_pose(*parent_pose, anchor, rot)
    if parent > 0:  # without body0 the joint is anchored to the world frame
        joint.CreateBody0Rel().SetTargets([root.AppendPath(m.body(parent).name)])
    joint.CreateBody1Rel().SetTargets([root.AppendPath(m.body(body).name)])
    joint.CreateLocalPos0Attr(Gf.Vec3f(*map(float, pos0)))
    joint.CreateLocalRot0Attr(Gf.Quatf(*map(float, rot0)))
    joint.CreateLocalPos1Attr(Gf.Vec3f(*map(float, anchor)))
    joint.CreateLocalRot1Attr(Gf.Quatf(*map(float, rot)))


def _write_geoms(stage, host_path: Sdf.Path, m, body: int, pose, first: int, materials, root) -> int:
    """Collision geoms of ``body`` onto its host body prim, numbered from ``first``; ``pose`` is
    body-in-host. Returns the number written."""
    count = 0
    for g in np.flatnonzero(m.geom_bodyid == body):
        if m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0:
            continue  # visual only
        _check_defaults(m, g)
        gtype, size = m.geom_type[g], m.geom_size[g]
        material = physics_material(stage, root, m.geom_friction[g], materials)
        path = host_path.AppendChild(m.geom(g).name or f"geom_{first + count}")
        count += 1
        pos, quat = compose_pose(*pose, m.geom_pos[g], m.geom_quat[g])
        if gtype == mujoco.mjtGeom.mjGEOM_BOX:
            kind = "box"
        elif gtype == mujoco.mjtGeom.mjGEOM_SPHERE:
            kind = "sphere"
        elif gtype == mujoco.mjtGeom.mjGEOM_CAPSULE:
            kind = "capsule"
        elif gtype == mujoco.mjtGeom.mjGEOM_CYLINDER:
            kind = "cylinder"
        elif gtype == mujoco.mjtGeom.mjGEOM_MESH:
            # MuJoCo's own hull, moved from the mesh's inertial frame into the host body frame.
            verts, faces = mesh_hull(m, m.geom_dataid[g])
            rot = np.zeros(9)
            mujoco.mju_quat2Mat(rot, quat)
            kind, size = "hull", (verts @ rot.reshape(3, 3).T + pos, faces)
            pos, quat = np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0])
        else:
            raise NotImplementedError(f"geom type {gtype} on body {m.body(body).name}")
        prim = collision_prim(stage, path, kind, size, material, pos, quat)
        if m.geom_margin[g] or m.geom_gap[g]:  # MuJoCo's defaults (0) are what the importer assumes
            _float_attr(prim, "mjc:margin", m.geom_margin[g])
            _float_attr(prim, "mjc:gap", m.geom_gap[g])
    return count


def _write_sites(stage, host_path: Sdf.Path, m, body: int, pose) -> None:
    for s in np.flatnonzero(m.site_bodyid == body):
        path = host_path.AppendChild(m.site(s).name)
        if m.site_type[s] == mujoco.mjtGeom.mjGEOM_SPHERE:
            prim = UsdGeom.Sphere.Define(stage, path).GetPrim()
            prim.GetAttribute("radius").Set(float(m.site_size[s, 0]))
            scale = None
        elif m.site_type[s] == mujoco.mjtGeom.mjGEOM_BOX:
            prim = UsdGeom.Cube.Define(stage, path).GetPrim()
            prim.GetAttribute("size").Set(2.0)
            scale = m.site_size[s]
        else:
            raise NotImplementedError(f"site {m.site(s).name}: type {m.site_type[s]}")
        UsdGeom.Imageable(prim).CreatePurposeAttr(UsdGeom.Tokens.guide)
        prim.AddAppliedSchema("MjcSiteAPI")
        set_pose(prim, *compose_pose(*pose, m.site_pos[s], m.site_quat[s]), scale)


def _body_prim(stage, root: Sdf.Path, name: str, bodies: set[str]) -> Usd.Prim:
    parts = name.split("/")
    if any(not Sdf.Path.IsValidIdentifier(p) for p in parts) or any(
        "/".join(parts[:i]) in bodies for i in range(1, len(parts))
    ):
        raise ValueError(f"body name {name!r} does not map to a flat USD path")
    for i in range(1, len(parts)):  # namespace Xforms such as /<robot>/hand
        UsdGeom.Xform.Define(stage, root.AppendPath("/".join(parts[:i])))
    return UsdGeom.Xform.Define(stage, root.AppendPath(name)).GetPrim()


def robot_stage(m: mujoco.MjModel, name: str) -> Usd.Stage:
    """The physics layer of one composed robot as an in-memory stage (see the module doc)."""
    stage, root_prim = new_stage(name)
    root = root_prim.GetPath()
    UsdPhysics.ArticulationRootAPI.Apply(root_prim)
    root_prim.AddAppliedSchema("NewtonArticulationRootAPI")
    # A robot never collides with its own links (TASK.md §1); Newton turns this into filter pairs.
    root_prim.CreateAttribute("newton:selfCollisionEnabled", Sdf.ValueTypeNames.Bool).Set(False)

    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)  # qpos = qpos0
    drives = _actuator_drives(m)
    host, pose = body_hosts(m)
    materials: dict = {}
    counters: dict[int, int] = {}
    bodies = {m.body(b).name for b in range(1, m.nbody)}
    for b in range(1, m.nbody):
        h = host[b]
        if h == 0:
            if np.any(m.geom_bodyid == b) or np.any(m.site_bodyid == b):
                raise NotImplementedError(f"massless world-welded body {m.body(b).name} has geoms or sites")
            continue
        host_path = root.AppendPath(m.body(h).name)
        if h == b:
            prim = _body_prim(stage, root, m.body(b).name, bodies)
            set_pose(prim, data.xpos[b], data.xquat[b])
            UsdPhysics.RigidBodyAPI.Apply(prim)
            set_mass(prim, m.body_mass[b], m.body_ipos[b], m.body_inertia[b], m.body_iquat[b])
            _float_attr(prim, "mjc:gravcomp", m.body_gravcomp[b])
            p = m.body_parentid[b]
            parent_pose = compose_pose(*pose[p], m.body_pos[b], m.body_quat[b])
            _write_joint(stage, root, m, b, parent_pose, host[p], drives)
        first = counters.get(h, 0)
        counters[h] = first + _write_geoms(stage, host_path, m, b, pose[b], first, materials, root)
        _write_sites(stage, host_path, m, b, pose[b])
    return stage
