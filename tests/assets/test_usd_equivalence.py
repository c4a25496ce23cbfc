"""The committed USD layers import into Newton as the composed MJCF does (both robots).

Where Newton's two importers represent the same thing differently the test maps one onto the
other (see docs/assets.md, "Importer differences"):

- massless welded bodies (UR5e ``base``, ``attachment``) are folded into their parent in USD;
- MJCF actuators import as MuJoCo ``CTRL_DIRECT`` actuators, USD drives as joint targets, so
  USD gains are compared with the MJCF actuators' gain/bias parameters;
- Gen3 meshes import as full meshes from MJCF (MuJoCo hulls them at ``maxhullvert`` 64) and as
  hulls of at most 64 vertices from USD.
"""

from __future__ import annotations

import itertools

import mujoco
import newton
import numpy as np
import pytest
import warp as wp
from scipy.spatial import cKDTree

from handover.assets import robot_usd_path, schema_resolvers
from handover.assets.geometry import mesh_hull
from handover.assets.robots import (
    FINGER_BASE_LINKS,
    MAX_HULL_VERTICES,
    PALM_BODY,
    ROBOTS,
    SENSOR_LINKS,
)

from ._helpers import GEOM_INDEX, Imported, RobotPair, new_builder

REL = 1e-6
POS_TOL = 1e-5  # [m]
ROT_TOL = 1e-5  # [rad]


def _folded(pair: RobotPair) -> set[str]:
    m = pair.mj
    return {m.body(b).name for b in range(1, m.nbody) if m.body_mass[b] == 0.0 and m.body_jntnum[b] == 0}


def _host(pair: RobotPair, name: str | None) -> str | None:
    """The body that carries MuJoCo body ``name`` in USD (folded bodies: their parent)."""
    m, folded = pair.mj, _folded(pair)
    while name in folded:
        parent = m.body_parentid[m.body(name).id]
        name = m.body(parent).name if parent > 0 else None
    return name


def _rel(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-30))


def _custom(builder: newton.ModelBuilder, key: str, rows: int | None = None) -> list:
    """Values of a custom attribute by row, defaults filled in (``rows`` for per-entity ones)."""
    attr = builder.custom_attributes[key]
    values = attr.values if rows is None else [attr.values.get(i) for i in range(rows)]
    return [attr.default if v is None else v for v in values]


def _dofs(imp: Imported, joint: int) -> range:
    b = imp.builder
    end = b.joint_qd_start[joint + 1] if joint + 1 < b.joint_count else b.joint_dof_count
    return range(b.joint_qd_start[joint], end)


def _rot_angle(qa, qb) -> float:
    """Angle [rad] between two (x, y, z, w) rotations (atan2 form: exact near zero)."""
    qa, qb = (np.asarray(q, np.float64) / np.linalg.norm(q) for q in (qa, qb))
    w = np.dot(qa, qb)  # real part of qa^-1 qb
    return 2.0 * np.arctan2(
        np.linalg.norm(qa[3] * qb[:3] - qb[3] * qa[:3] - np.cross(qa[:3], qb[:3])), abs(w)
    )


def test_bodies_and_mass_properties(robot_pair: RobotPair):
    usd, mjcf, folded = robot_pair.usd, robot_pair.mjcf, _folded(robot_pair)
    assert set(usd.body) == set(mjcf.body) - folded
    for name in folded:
        assert mjcf.builder.body_mass[mjcf.body[name]] == 0.0
    for name, i in usd.body.items():
        j = mjcf.body[name]
        assert usd.builder.body_mass[i] == pytest.approx(mjcf.builder.body_mass[j], rel=REL), name
        np.testing.assert_allclose(usd.builder.body_com[i], mjcf.builder.body_com[j], atol=1e-7, err_msg=name)
        assert _rel(usd.builder.body_inertia[i], mjcf.builder.body_inertia[j]) < REL, name
    assert _custom(usd.builder, "mujoco:gravcomp", usd.builder.body_count) == [1.0] * len(usd.body)


def test_named_frames(robot_pair: RobotPair):
    """What the scene looks up by name exists in the USD import: bodies, sites, driven joints."""
    spec, usd = ROBOTS[robot_pair.name], robot_pair.usd
    links = [spec.hand_link(link) for link in (PALM_BODY, *FINGER_BASE_LINKS, *SENSOR_LINKS)]
    assert set(links) <= set(usd.body)
    b = usd.builder
    sites = {b.shape_label[s] for s in range(b.shape_count) if b.shape_flags[s] & newton.ShapeFlags.SITE}
    assert any(label.endswith("/" + spec.flange_site) for label in sites)
    for joint in (*spec.arm_joints, *spec.hand_joints):
        dof = b.joint_qd_start[usd.joint[joint]]
        assert b.joint_type[usd.joint[joint]] == newton.JointType.REVOLUTE, joint
        assert b.joint_target_mode[dof] == int(newton.JointTargetMode.POSITION), joint


def test_joints(robot_pair: RobotPair):
    usd, mjcf, folded = robot_pair.usd, robot_pair.mjcf, _folded(robot_pair)
    assert set(usd.joint) == set(mjcf.joint) - {b + "_joint" for b in folded}
    actuator = {
        key: _custom(mjcf.builder, f"mujoco:actuator_{key}")
        for key in ("trnid", "gainprm", "biasprm", "forcerange", "has_forcerange")
    }
    actuator_of_dof = {int(t[0]): a for a, t in enumerate(actuator["trnid"])}
    ub, mb = usd.builder, mjcf.builder
    usd_name = {i: n for n, i in usd.body.items()} | {-1: None}
    mjcf_name = {i: n for n, i in mjcf.body.items()} | {-1: None}
    for name, i in usd.joint.items():
        j = mjcf.joint[name]
        assert ub.joint_type[i] == mb.joint_type[j], name
        assert usd_name[ub.joint_child[i]] == mjcf_name[mb.joint_child[j]], name
        assert usd_name[ub.joint_parent[i]] == _host(robot_pair, mjcf_name[mb.joint_parent[j]]), name
        for du, dm in zip(_dofs(usd, i), _dofs(mjcf, j), strict=True):
            # Axis and anchor in the child frame (the parent side is checked through FK).
            xc_u, xc_m = ub.joint_X_c[i], mb.joint_X_c[j]
            np.testing.assert_allclose(xc_u.p, xc_m.p, atol=1e-7, err_msg=name)
            axis_u = wp.quat_rotate(xc_u.q, wp.vec3(*ub.joint_axis[du]))
            axis_m = wp.quat_rotate(xc_m.q, wp.vec3(*mb.joint_axis[dm]))
            np.testing.assert_allclose(axis_u, axis_m, atol=1e-7, err_msg=name)
            for attr in ("joint_limit_lower", "joint_limit_upper", "joint_armature", "joint_friction"):
                assert getattr(ub, attr)[du] == pytest.approx(getattr(mb, attr)[dm], rel=REL, abs=1e-9), name
            assert ub.joint_damping[du] == pytest.approx(mb.joint_damping[dm], abs=1e-9), name
            a = actuator_of_dof[dm]  # every DOF of these robots has a PD position actuator
            assert ub.joint_target_mode[du] == int(newton.JointTargetMode.POSITION), name
            assert ub.joint_target_ke[du] == pytest.approx(actuator["gainprm"][a][0], rel=REL), name
            assert ub.joint_target_kd[du] == pytest.approx(-actuator["biasprm"][a][2], rel=REL), name
            effort = np.max(np.abs(actuator["forcerange"][a])) if actuator["has_forcerange"][a] else np.inf
            assert ub.joint_effort_limit[du] == pytest.approx(effort, rel=REL), name
    # Joint limits keep MuJoCo's default solref in both (MjcJointAPI on the USD joints).
    assert _custom(ub, "mujoco:solreflimit_mode", ub.joint_dof_count) == _custom(
        mb, "mujoco:solreflimit_mode", mb.joint_dof_count
    )


def _colliders(imp: Imported) -> dict[tuple[str, str], int]:
    """(MuJoCo body name, geom_<k>) -> shape index, colliding shapes only."""
    b = imp.builder
    name_of = {i: n for n, i in imp.body.items()}
    out = {}
    for s in range(b.shape_count):
        if b.shape_flags[s] & newton.ShapeFlags.COLLIDE_SHAPES:
            k = GEOM_INDEX.search(b.shape_label[s]).group(1)
            out[(name_of[b.shape_body[s]], f"geom_{k}")] = s
    return out


def _body_frame_vertices(b: newton.ModelBuilder, s: int) -> np.ndarray:
    verts = np.asarray(b.shape_source[s].vertices, float) * np.asarray(b.shape_scale[s], float)
    x = b.shape_transform[s]
    rot = np.array(wp.quat_to_matrix(x.q), float).reshape(3, 3)
    return verts @ rot.T + np.asarray(x.p, float)


def _mujoco_hull(vertices: np.ndarray, maxhullvert: int) -> np.ndarray:
    """Vertices of the hull MuJoCo builds for a point set (as SolverMuJoCo hands meshes over)."""
    spec = mujoco.MjSpec()
    spec.add_mesh(name="mesh", uservert=vertices.ravel().tolist(), maxhullvert=maxhullvert)
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname="mesh")
    m = spec.compile()
    verts, _ = mesh_hull(m, 0)
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, m.geom_quat[0])  # undo MuJoCo's recentring of the mesh
    return verts @ rot.reshape(3, 3).T + m.geom_pos[0]


def test_collision_shapes(robot_pair: RobotPair):
    usd, mjcf = robot_pair.usd, robot_pair.mjcf
    cu, cm = _colliders(usd), _colliders(mjcf)
    assert set(cu) == set(cm)
    ub, mb = usd.builder, mjcf.builder
    for key, su in cu.items():
        sm = cm[key]
        for attr in (
            "shape_material_mu",
            "shape_material_mu_torsional",
            "shape_material_mu_rolling",
            "shape_margin",
        ):
            assert getattr(ub, attr)[su] == pytest.approx(getattr(mb, attr)[sm], rel=REL), (key, attr)
        if mb.shape_type[sm] == newton.GeoType.MESH:
            # MJCF: the full mesh, hulled by MuJoCo inside SolverMuJoCo; USD: that hull already.
            assert ub.shape_type[su] == newton.GeoType.CONVEX_MESH, key
            hull = _body_frame_vertices(ub, su)
            reference = _mujoco_hull(_body_frame_vertices(mb, sm), mb.shape_source[sm].maxhullvert)
            assert len(hull) == len(reference) <= MAX_HULL_VERTICES, key
            assert cKDTree(reference).query(hull)[0].max() < 1e-6, key
            # ... and MuJoCo does not reduce the USD hull any further.
            again = _mujoco_hull(hull, ub.shape_source[su].maxhullvert)
            assert len(again) == len(hull) and cKDTree(hull).query(again)[0].max() < 1e-7, key
            continue
        assert ub.shape_type[su] == mb.shape_type[sm], key
        np.testing.assert_allclose(ub.shape_scale[su], mb.shape_scale[sm], rtol=REL, err_msg=str(key))
        xu, xm = ub.shape_transform[su], mb.shape_transform[sm]
        np.testing.assert_allclose(xu.p, xm.p, atol=1e-7, err_msg=str(key))
        assert _rot_angle(np.array(xu.q), np.array(xm.q)) < 1e-6, key


def _fk(imp: Imported, joint_q: dict[str, float]) -> np.ndarray:
    q = imp.model.joint_q.numpy().copy()  # numpy() aliases the model array on the CPU
    for name, value in joint_q.items():
        q[imp.builder.joint_q_start[imp.joint[name]]] = value
    state = imp.model.state()
    newton.eval_fk(imp.model, wp.array(q, dtype=float), imp.model.joint_qd, state)
    return state.body_q.numpy()


def _site_poses(imp: Imported, body_q: np.ndarray) -> dict[str, np.ndarray]:
    b = imp.builder
    out = {}
    for s in range(b.shape_count):
        if b.shape_flags[s] & newton.ShapeFlags.SITE:
            x = wp.transform(*body_q[b.shape_body[s]]) * b.shape_transform[s]
            out[b.shape_label[s].rsplit("/", 1)[-1]] = np.array([*x.p, *x.q])
    return out


def test_forward_kinematics(robot_pair: RobotPair):
    """Body and site poses agree at random joint configurations within the limits."""
    m, rng = robot_pair.mj, np.random.default_rng(0)
    hinges = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    lo = np.where(m.jnt_limited[hinges], m.jnt_range[hinges, 0], -np.pi)
    hi = np.where(m.jnt_limited[hinges], m.jnt_range[hinges, 1], np.pi)
    for _ in range(8):
        q = dict(zip((m.joint(j).name for j in hinges), rng.uniform(lo, hi), strict=True))
        bu, bm = _fk(robot_pair.usd, q), _fk(robot_pair.mjcf, q)
        for name, i in robot_pair.usd.body.items():
            j = robot_pair.mjcf.body[name]
            np.testing.assert_allclose(bu[i, :3], bm[j, :3], atol=POS_TOL, err_msg=name)
            assert _rot_angle(bu[i, 3:], bm[j, 3:]) < ROT_TOL, name
        su, sm = _site_poses(robot_pair.usd, bu), _site_poses(robot_pair.mjcf, bm)
        assert set(su) == set(sm) and su
        for name in su:
            np.testing.assert_allclose(su[name][:3], sm[name][:3], atol=POS_TOL, err_msg=name)
            assert _rot_angle(su[name][3:], sm[name][3:]) < ROT_TOL, name


def test_base_xform(robot_pair: RobotPair):
    """``add_usd(xform=...)`` places the whole robot rigidly (how the scene mounts the bases)."""
    base = wp.transform((-1.25, 0.3, 0.1), wp.quat_from_axis_angle(wp.vec3(0.0, 0.0, 1.0), 2.5))
    builder = new_builder()
    builder.add_usd(str(robot_usd_path(robot_pair.name)), xform=base, schema_resolvers=schema_resolvers())
    model = builder.finalize()
    moved, here = model.state(), robot_pair.usd.model.state()
    newton.eval_fk(model, model.joint_q, model.joint_qd, moved)
    newton.eval_fk(robot_pair.usd.model, robot_pair.usd.model.joint_q, robot_pair.usd.model.joint_qd, here)
    for a, b in zip(moved.body_q.numpy(), here.body_q.numpy(), strict=True):
        expected = base * wp.transform(*b)
        np.testing.assert_allclose(a[:3], expected.p, atol=1e-6)
        assert _rot_angle(a[3:], np.array(expected.q)) < 1e-6


def _filtered(imp: Imported) -> set[frozenset]:
    names = {s: k for k, s in _colliders(imp).items()}
    pairs = {
        frozenset((names[a], names[b]))
        for a, b in imp.builder.shape_collision_filter_pairs
        if a in names and b in names
    }
    return {p for p in pairs if len({body for body, _ in p}) == 2}


def test_no_self_collision(robot_pair: RobotPair):
    """Every pair of the robot's own colliders on different bodies (shapes of one body never
    collide) is filtered, in both imports."""
    colliders = list(_colliders(robot_pair.usd))
    every_pair = {frozenset((a, b)) for a, b in itertools.combinations(colliders, 2) if a[0] != b[0]}
    assert _filtered(robot_pair.usd) == every_pair
    assert _filtered(robot_pair.mjcf) == every_pair
