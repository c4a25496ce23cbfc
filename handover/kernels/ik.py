"""One damped-least-squares IK step of a serial arm, batched over worlds (TASK.md §5, §8).

For an arm of n revolute joints driving a tool body, the geometric Jacobian (world frame, rows
linear then angular) has column i = [a_i x (p_tool - p_i); a_i], with a_i the joint axis and p_i
the joint anchor in world coordinates, both read from ``body_q`` of the joint's child body and the
model's ``joint_X_c`` / ``joint_axis`` (a revolute joint's axis and anchor are the same seen from
parent or child). The step is dq = J^T (J J^T + lambda^2 I)^-1 e, with e = [p_target - p_tool;
rotation vector of q_target q_tool^-1], solved by a 6x6 Cholesky factorisation per world; the new
joint targets are the measured joint angles plus dq. Works for any n (6 for the UR5e, 7 for the
Gen3). One thread per world; no host synchronisation, so it can be graph-captured.
"""

from __future__ import annotations

import warp as wp

mat66 = wp.types.matrix(shape=(6, 6), dtype=wp.float32)
vec6 = wp.types.vector(length=6, dtype=wp.float32)


@wp.func
def quat_rotation_vector(q: wp.quat) -> wp.vec3:
    """Rotation vector (axis * angle [rad], angle in [0, pi]) of a unit quaternion, short arc."""
    v = wp.vec3(q[0], q[1], q[2])
    w = q[3]
    if w < 0.0:
        v = -v
        w = -w
    s = wp.length(v)
    if s < 1.0e-12:
        return 2.0 * v  # first order: angle = 2 |v|
    return v * (2.0 * wp.atan2(s, w) / s)


@wp.func
def pose_error(current: wp.transform, target: wp.transform) -> vec6:
    """[p_target - p_current; rotation vector of q_target q_current^-1], world frame [m, rad]."""
    dp = wp.transform_get_translation(target) - wp.transform_get_translation(current)
    dr = quat_rotation_vector(wp.transform_get_rotation(target) * wp.quat_inverse(wp.transform_get_rotation(current)))
    return vec6(dp[0], dp[1], dp[2], dr[0], dr[1], dr[2])


@wp.func
def cholesky_solve66(a: mat66, b: vec6) -> vec6:
    """Solve a x = b for a symmetric positive-definite 6x6 matrix (Cholesky, lower factor)."""
    low = mat66()
    for j in range(6):
        diag = a[j, j]
        for k in range(j):
            diag -= low[j, k] * low[j, k]
        ljj = wp.sqrt(wp.max(diag, 1.0e-20))
        low[j, j] = ljj
        for i in range(j + 1, 6):
            s = a[i, j]
            for k in range(j):
                s -= low[i, k] * low[j, k]
            low[i, j] = s / ljj
    y = vec6()
    for i in range(6):
        s = b[i]
        for k in range(i):
            s -= low[i, k] * y[k]
        y[i] = s / low[i, i]
    x = vec6()
    for ii in range(6):
        i = 5 - ii
        s = y[i]
        for k in range(i + 1, 6):
            s -= low[k, i] * x[k]
        x[i] = s / low[i, i]
    return x


@wp.kernel
def compute_arm_jacobian(
    body_q: wp.array[wp.transform],
    joint_X_c: wp.array[wp.transform],
    joint_axis: wp.array[wp.vec3],
    joint_child: wp.array[wp.int32],
    joint_qd_start: wp.array[wp.int32],
    arm_joints: wp.array[wp.int32],
    joints_per_world: int,
    bodies_per_world: int,
    tool_body: int,
    # outputs
    jacobian: wp.array3d[float],
):
    """Geometric tool Jacobian of every world's arm, shape (world_count, 6, n)."""
    w = wp.tid()
    p_tool = wp.transform_get_translation(body_q[w * bodies_per_world + tool_body])
    for i in range(arm_joints.shape[0]):
        j = w * joints_per_world + arm_joints[i]
        joint_frame = body_q[joint_child[j]] * wp.transform_inverse(joint_X_c[j])
        axis = wp.quat_rotate(wp.transform_get_rotation(joint_frame), joint_axis[joint_qd_start[j]])
        lin = wp.cross(axis, p_tool - wp.transform_get_translation(joint_frame))
        for r in range(3):
            jacobian[w, r, i] = lin[r]
            jacobian[w, r + 3, i] = axis[r]


@wp.kernel
def apply_dls_step(
    jacobian: wp.array3d[float],
    body_q: wp.array[wp.transform],
    target_pose: wp.array[wp.transform],
    bodies_per_world: int,
    tool_body: int,
    joint_q: wp.array[float],
    arm_coords: wp.array[wp.int32],
    coords_per_world: int,
    damping: float,
    # outputs
    joint_target_q: wp.array[float],
):
    """joint_target_q[arm] = joint_q[arm] + J^T (J J^T + damping^2 I)^-1 e, per world."""
    w = wp.tid()
    e = pose_error(body_q[w * bodies_per_world + tool_body], target_pose[w])
    n = arm_coords.shape[0]
    a = mat66()
    for r in range(6):
        for c in range(6):
            s = float(0.0)  # noqa: UP018
            for k in range(n):
                s += jacobian[w, r, k] * jacobian[w, c, k]
            a[r, c] = s
        a[r, r] = a[r, r] + damping * damping
    y = cholesky_solve66(a, e)
    for k in range(n):
        dq = float(0.0)  # noqa: UP018
        for r in range(6):
            dq += jacobian[w, r, k] * y[r]
        i = w * coords_per_world + arm_coords[k]
        joint_target_q[i] = joint_q[i] + dq


def launch_compute_arm_jacobian(
    *,
    body_q: wp.array,
    joint_X_c: wp.array,
    joint_axis: wp.array,
    joint_child: wp.array,
    joint_qd_start: wp.array,
    arm_joints: wp.array,
    joints_per_world: int,
    bodies_per_world: int,
    tool_body: int,
    jacobian: wp.array,
) -> None:
    """Launch :func:`compute_arm_jacobian`.

    Args:
        body_q: body poses (world frame), ``wp.transform``, shape (world_count * bodies_per_world,).
        joint_X_c, joint_axis, joint_child, joint_qd_start: the ``newton.Model`` arrays of the same names.
        arm_joints: the arm's revolute joints within one world, base to flange, int32, shape (n,).
        joints_per_world, bodies_per_world: index strides between worlds.
        tool_body: tool body index within one world (its origin is the tool point).
        jacobian: output [m/rad; -], float32, shape (world_count, 6, n), rows (linear xyz, angular xyz).
    """
    wp.launch(
        compute_arm_jacobian,
        dim=jacobian.shape[0],
        inputs=[body_q, joint_X_c, joint_axis, joint_child, joint_qd_start, arm_joints, joints_per_world,
                bodies_per_world, tool_body],
        outputs=[jacobian],
        device=jacobian.device,
    )


def launch_apply_dls_step(
    *,
    jacobian: wp.array,
    body_q: wp.array,
    target_pose: wp.array,
    bodies_per_world: int,
    tool_body: int,
    joint_q: wp.array,
    arm_coords: wp.array,
    coords_per_world: int,
    damping: float,
    joint_target_q: wp.array,
) -> None:
    """Launch :func:`apply_dls_step`.

    Args:
        jacobian: from :func:`launch_compute_arm_jacobian`, shape (world_count, 6, n).
        body_q: body poses (world frame), shape (world_count * bodies_per_world,).
        target_pose: tool target (world frame), ``wp.transform``, shape (world_count,).
        bodies_per_world, tool_body: as for the Jacobian.
        joint_q: measured joint coordinates [rad], shape (world_count * coords_per_world,).
        arm_coords: the arm joints' coordinate indices within one world, int32, shape (n,).
        coords_per_world: coordinate stride between worlds.
        damping: lambda of the damped least squares [-] (TASK.md §5: 0.01).
        joint_target_q: output; only the arm coordinates are written [rad].
    """
    wp.launch(
        apply_dls_step,
        dim=jacobian.shape[0],
        inputs=[jacobian, body_q, target_pose, bodies_per_world, tool_body, joint_q, arm_coords, coords_per_world,
                damping],
        outputs=[joint_target_q],
        device=jacobian.device,
    )
