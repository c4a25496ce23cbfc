"""The damped-least-squares IK kernels against NumPy: finite-difference Jacobian and DLS solve."""

from __future__ import annotations

import numpy as np
import pytest
import warp as wp
from scipy.spatial.transform import Rotation

from handover.kernels import launch_apply_dls_step, launch_compute_arm_jacobian

WORLDS = 8


@pytest.fixture(scope="module")
def receiver_model():
    """The receiver robot alone (Gen3 + Allegro), replicated, on CPU."""
    import newton

    from handover.assets import RECEIVER, robot_usd_path

    robot = newton.ModelBuilder()
    robot.add_usd(str(robot_usd_path(RECEIVER.name)), load_visual_shapes=False)
    builder = newton.ModelBuilder()
    builder.replicate(robot, WORLDS)
    model = builder.finalize(device="cpu")
    labels = [label.split("/")[-1] for label in robot.joint_label]
    arm = np.array([labels.index(name) for name in RECEIVER.arm_joints], dtype=np.int32)
    palm = [label.split("/")[-1] for label in robot.body_label].index("palm")
    return model, robot, arm, palm


def _fk(model, joint_q: np.ndarray) -> np.ndarray:
    import newton

    state = model.state()
    newton.eval_fk(model, wp.array(joint_q, dtype=wp.float32), model.joint_qd, state)
    return state.body_q.numpy()


def _random_q(rng, model, robot, arm) -> np.ndarray:
    q = model.joint_q.numpy().copy()
    lo, hi = model.joint_limit_lower.numpy(), model.joint_limit_upper.numpy()
    starts = np.asarray(robot.joint_q_start)
    for w in range(WORLDS):
        for j in arm:
            c = w * robot.joint_coord_count + starts[j]
            q[c] = rng.uniform(max(lo[c], -np.pi), min(hi[c], np.pi))
    return q


def test_jacobian_matches_finite_differences(rng, receiver_model):
    model, robot, arm, palm = receiver_model
    q = _random_q(rng, model, robot, arm)
    body_q = _fk(model, q)
    jacobian = wp.zeros((WORLDS, 6, len(arm)), dtype=wp.float32)
    launch_compute_arm_jacobian(
        body_q=wp.array(body_q, dtype=wp.transform), joint_X_c=model.joint_X_c, joint_axis=model.joint_axis,
        joint_child=model.joint_child, joint_qd_start=model.joint_qd_start, arm_joints=wp.array(arm, dtype=wp.int32),
        joints_per_world=robot.joint_count, bodies_per_world=robot.body_count, tool_body=palm, jacobian=jacobian,
    )  # fmt: skip
    h = 1e-3
    starts = np.asarray(robot.joint_q_start)
    tool = np.arange(WORLDS) * robot.body_count + palm
    for i, j in enumerate(arm):
        plus, minus = q.copy(), q.copy()
        coords = np.arange(WORLDS) * robot.joint_coord_count + starts[j]
        plus[coords] += h
        minus[coords] -= h
        bp, bm = _fk(model, plus)[tool], _fk(model, minus)[tool]
        lin = (bp[:, :3] - bm[:, :3]) / (2 * h)
        ang = (Rotation.from_quat(bp[:, 3:]) * Rotation.from_quat(bm[:, 3:]).inv()).as_rotvec() / (2 * h)
        np.testing.assert_allclose(jacobian.numpy()[:, :3, i], lin, atol=2e-3)
        np.testing.assert_allclose(jacobian.numpy()[:, 3:, i], ang, atol=2e-3)


@pytest.mark.parametrize("n", [6, 7])
def test_dls_step_matches_numpy(rng, n):
    damping = 0.01
    # Singular values in [0.2, 2] (an arm away from singularities) keep float32 errors small.
    u = Rotation.random(WORLDS, random_state=rng).as_matrix()
    u = np.stack([np.block([[a, np.zeros((3, 3))], [np.zeros((3, 3)), b]]) for a, b in zip(u, u[::-1], strict=True)])
    v = np.linalg.qr(rng.normal(size=(WORLDS, n, n)))[0]
    s = np.zeros((WORLDS, 6, n))
    s[:, range(6), range(6)] = rng.uniform(0.2, 2.0, (WORLDS, 6))
    jac = (u @ s @ v.transpose(0, 2, 1)).astype(np.float32)
    current = np.concatenate([rng.uniform(-1, 1, (WORLDS, 3)), Rotation.random(WORLDS, random_state=rng).as_quat()], 1)
    delta = Rotation.from_rotvec(rng.uniform(-0.3, 0.3, (WORLDS, 3)))
    target_q = (delta * Rotation.from_quat(current[:, 3:])).as_quat() * rng.choice([-1.0, 1.0], (WORLDS, 1))
    target = np.concatenate([current[:, :3] + rng.uniform(-0.05, 0.05, (WORLDS, 3)), target_q], 1)
    current, target = current.astype(np.float32), target.astype(np.float32)
    coords_per_world = n + 3
    arm_coords = rng.permutation(coords_per_world)[:n].astype(np.int32)
    joint_q = rng.uniform(-1, 1, WORLDS * coords_per_world).astype(np.float32)
    out = wp.array(np.full(WORLDS * coords_per_world, 7.0, dtype=np.float32))
    launch_apply_dls_step(
        jacobian=wp.array(jac), body_q=wp.array(current, dtype=wp.transform),
        target_pose=wp.array(target, dtype=wp.transform), bodies_per_world=1, tool_body=0,
        joint_q=wp.array(joint_q), arm_coords=wp.array(arm_coords), coords_per_world=coords_per_world,
        damping=damping, joint_target_q=out,
    )  # fmt: skip
    relative = Rotation.from_quat(target[:, 3:].astype(np.float64)) * Rotation.from_quat(current[:, 3:]).inv()
    error = np.concatenate([target[:, :3].astype(np.float64) - current[:, :3], relative.as_rotvec()], 1)
    expected = np.full((WORLDS, coords_per_world), 7.0)
    q = joint_q.reshape(WORLDS, coords_per_world)
    for w in range(WORLDS):
        j = jac[w].astype(np.float64)
        dq = j.T @ np.linalg.solve(j @ j.T + damping**2 * np.eye(6), error[w])
        expected[w, arm_coords] = q[w, arm_coords] + dq
    np.testing.assert_allclose(out.numpy().reshape(WORLDS, coords_per_world), expected, rtol=1e-4, atol=2e-5)


def test_dls_step_converges_on_the_arm(rng, receiver_model):
    """Repeated steps from a random configuration reach a reachable target pose."""
    model, robot, arm, palm = receiver_model
    q_goal = _random_q(rng, model, robot, arm)
    tool = np.arange(WORLDS) * robot.body_count + palm
    target = wp.array(_fk(model, q_goal)[tool], dtype=wp.transform)
    starts = np.asarray(robot.joint_q_start)
    arm_coords = wp.array(starts[arm].astype(np.int32))
    q = q_goal.copy()
    coords = (np.arange(WORLDS)[:, None] * robot.joint_coord_count + starts[arm]).ravel()
    q[coords] += rng.uniform(-0.2, 0.2, len(coords))
    jacobian = wp.zeros((WORLDS, 6, len(arm)), dtype=wp.float32)
    for _ in range(30):
        body_q = wp.array(_fk(model, q), dtype=wp.transform)
        launch_compute_arm_jacobian(
            body_q=body_q, joint_X_c=model.joint_X_c, joint_axis=model.joint_axis, joint_child=model.joint_child,
            joint_qd_start=model.joint_qd_start, arm_joints=wp.array(arm), joints_per_world=robot.joint_count,
            bodies_per_world=robot.body_count, tool_body=palm, jacobian=jacobian,
        )  # fmt: skip
        out = wp.array(q)
        launch_apply_dls_step(
            jacobian=jacobian, body_q=body_q, target_pose=target, bodies_per_world=robot.body_count, tool_body=palm,
            joint_q=wp.array(q), arm_coords=arm_coords, coords_per_world=robot.joint_coord_count, damping=0.01,
            joint_target_q=out,
        )  # fmt: skip
        q = out.numpy()
    reached = _fk(model, q)[tool]
    goal = target.numpy()
    np.testing.assert_allclose(reached[:, :3], goal[:, :3], atol=1e-4)
    angle = (Rotation.from_quat(reached[:, 3:]) * Rotation.from_quat(goal[:, 3:]).inv()).magnitude()
    assert angle.max() < 1e-3
