"""Pose distances of TASK.md §6 (``dq``, ``euler``, ``matrix``), batched over worlds.

Every distance returns ``wp.vec3(total, translation, rotation)``:

* ``translation`` is always the Euclidean distance ||t_a - t_b|| [m] (paper Fig. 7b/e);
* ``rotation`` is ||P(sigma_diff) - I||_2 [-] for ``dq`` (paper Fig. 7c), ||e_a - e_b|| [rad] for
  ``euler`` and the relative angle theta [rad] for ``matrix``;
* ``total`` is the reward distance d: ``dq``/``l2`` = ||sigma_diff - I||_2 over 8 components,
  ``dq``/``sum`` = ||P - I|| + ||D||, ``euler`` = psi trans + mu rot, ``matrix`` = psi trans + beta rot.
  For ``dq`` the parts do not add up to the total (its translation term is 1/2 ||t_a - t_b||).

All three are symmetric, d(a, b) = d(b, a). Poses are ``wp.transform`` in one common frame.
"""

from __future__ import annotations

import warp as wp

from handover.kernels.config import COMBINES, DISTANCES, EULER_RANGES, RewardConfig
from handover.kernels.dual_quat import (
    dq_canonical,
    dq_difference,
    dq_dual,
    dq_from_transform,
    dq_primary,
    quat_conjugate,
)

DISTANCE_DQ = wp.constant(0)
DISTANCE_EULER = wp.constant(1)
DISTANCE_MATRIX = wp.constant(2)
COMBINE_L2 = wp.constant(0)
COMBINE_SUM = wp.constant(1)
EULER_RANGE_PI = wp.constant(0)
EULER_RANGE_TWO_PI = wp.constant(1)
TWO_PI = wp.constant(6.283185307179586)


@wp.struct
class DistanceParams:
    """Distance selection and scales, passed by value to kernels (re-capture a graph after a change)."""

    kind: wp.int32
    """0 ``dq``, 1 ``euler``, 2 ``matrix`` (index into :data:`~handover.kernels.config.DISTANCES`)."""
    combine: wp.int32
    """0 ``l2``, 1 ``sum`` (index into :data:`~handover.kernels.config.COMBINES`)."""
    euler_range: wp.int32
    """0 angles in (-pi, pi], 1 wrapped to [0, 2 pi) (index into ``EULER_RANGES``)."""
    psi: wp.float32
    """Translation scale [1/m]."""
    mu: wp.float32
    """Euler-angle scale [1/rad]."""
    beta: wp.float32
    """Relative-angle scale [1/rad]."""


def distance_params_from_config(cfg: RewardConfig) -> DistanceParams:
    """Build the :class:`DistanceParams` struct of a validated :class:`RewardConfig`."""
    params = DistanceParams()
    params.kind = DISTANCES.index(cfg.distance)
    params.combine = COMBINES.index(cfg.combine)
    params.euler_range = EULER_RANGES.index(cfg.euler_range)
    params.psi = cfg.psi
    params.mu = cfg.mu
    params.beta = cfg.beta
    return params


@wp.func
def quat_relative_angle(qa: wp.quat, qb: wp.quat) -> float:
    """theta = acos((tr(R_a^T R_b) - 1) / 2) in [0, pi] [rad], for unit quaternions.

    Evaluated as 2 atan2(|v|, |w|) of q_a* q_b, which equals the acos form exactly but keeps
    float32 accuracy near theta = 0 (acos there loses about sqrt(eps) ~ 3e-4 rad).
    """
    r = quat_conjugate(qa) * qb
    return 2.0 * wp.atan2(wp.length(wp.vec3(r[0], r[1], r[2])), wp.abs(r[3]))


@wp.func
def _wrap_two_pi(angle: float) -> float:
    """angle mod 2 pi in [0, 2 pi), like torch's ``%`` in IsaacLab 1.x ``euler_xyz_from_quat``."""
    return angle - TWO_PI * wp.floor(angle / TWO_PI)


@wp.func
def quat_to_euler_xyz(q: wp.quat, euler_range: int) -> wp.vec3:
    """Extrinsic XYZ Euler angles (roll, pitch, yaw) [rad], R = Rz(yaw) Ry(pitch) Rx(roll).

    Same as scipy ``Rotation.as_euler("xyz")`` and IsaacLab's ``euler_xyz_from_quat``. With
    ``euler_range`` 0: roll, yaw in (-pi, pi], pitch in [-pi/2, pi/2]; with 1 each angle is wrapped
    to [0, 2 pi) as IsaacLab 1.x (the authors' code) did. Uses homogeneous rotation-matrix entries,
    so q need not be exactly unit; roll and yaw are ill-defined at pitch = +-pi/2 (gimbal lock).
    """
    x = q[0]
    y = q[1]
    z = q[2]
    w = q[3]
    r00 = w * w + x * x - y * y - z * z
    r10 = 2.0 * (x * y + w * z)
    r20 = 2.0 * (x * z - w * y)
    r21 = 2.0 * (y * z + w * x)
    r22 = w * w - x * x - y * y + z * z
    # atan2 against the column norm keeps pitch accurate near +-pi/2, where asin is ill-conditioned.
    e = wp.vec3(
        wp.atan2(r21, r22),
        wp.atan2(-r20, wp.sqrt(r00 * r00 + r10 * r10)),
        wp.atan2(r10, r00),
    )
    if euler_range == EULER_RANGE_TWO_PI:
        e = wp.vec3(_wrap_two_pi(e[0]), _wrap_two_pi(e[1]), _wrap_two_pi(e[2]))
    return e


@wp.func
def dist_dq(a: wp.transform, b: wp.transform, combine: int) -> wp.vec3:
    """Dual-quaternion distance (total, ||t_a - t_b|| [m], ||P(sigma_diff) - I||) (paper eq. 7).

    sigma_diff = sigma_a* (x) sigma_b, sign chosen so that its real part is >= 0 (sigma and -sigma
    are one pose), which makes the distance invariant to the sign of either input quaternion.
    ``l2``: d = sqrt(||P - I||^2 + ||D||^2) = sqrt(4 sin^2(theta/4) + ||dt||^2 / 4);
    ``sum``: d = ||P - I|| + ||D|| = 2 sin(theta/4) + ||dt|| / 2.
    """
    diff = dq_canonical(dq_difference(dq_from_transform(a), dq_from_transform(b)))
    p = dq_primary(diff)
    rot = wp.sqrt((p[3] - 1.0) * (p[3] - 1.0) + p[0] * p[0] + p[1] * p[1] + p[2] * p[2])
    dual = wp.length(dq_dual(diff))
    total = rot + dual
    if combine == COMBINE_L2:
        total = wp.sqrt(rot * rot + dual * dual)
    trans = wp.length(wp.transform_get_translation(a) - wp.transform_get_translation(b))
    return wp.vec3(total, trans, rot)


@wp.func
def dist_euler(a: wp.transform, b: wp.transform, psi: float, mu: float, euler_range: int) -> wp.vec3:
    """psi ||t_a - t_b|| + mu ||e_a - e_b||, e = extrinsic XYZ Euler angles (paper d_EULER).

    Returns (total, ||t_a - t_b|| [m], ||e_a - e_b|| [rad]). The angle difference is not wrapped
    (as in the paper), so the distance jumps where an angle crosses the range boundary.
    """
    ea = quat_to_euler_xyz(wp.transform_get_rotation(a), euler_range)
    eb = quat_to_euler_xyz(wp.transform_get_rotation(b), euler_range)
    rot = wp.length(ea - eb)
    trans = wp.length(wp.transform_get_translation(a) - wp.transform_get_translation(b))
    return wp.vec3(psi * trans + mu * rot, trans, rot)


@wp.func
def dist_matrix(a: wp.transform, b: wp.transform, psi: float, beta: float) -> wp.vec3:
    """psi ||t_a - t_b|| + beta theta (paper d_MAT); returns (total, trans [m], theta [rad])."""
    theta = quat_relative_angle(wp.transform_get_rotation(a), wp.transform_get_rotation(b))
    trans = wp.length(wp.transform_get_translation(a) - wp.transform_get_translation(b))
    return wp.vec3(psi * trans + beta * theta, trans, theta)


@wp.func
def pose_distance(a: wp.transform, b: wp.transform, params: DistanceParams) -> wp.vec3:
    """The distance selected by ``params.kind``; (total, translation [m], rotation)."""
    # The selector is uniform over a launch, so the branch costs no divergence on CUDA.
    if params.kind == DISTANCE_EULER:
        return dist_euler(a, b, params.psi, params.mu, params.euler_range)
    if params.kind == DISTANCE_MATRIX:
        return dist_matrix(a, b, params.psi, params.beta)
    return dist_dq(a, b, params.combine)


@wp.kernel
def compute_pose_distances(
    pose_a: wp.array[wp.transform],
    pose_b: wp.array[wp.transform],
    params: DistanceParams,
    # outputs
    distance: wp.array[wp.vec3],
):
    """distance[i] = pose_distance(pose_a[i], pose_b[i]); one thread per world."""
    i = wp.tid()
    distance[i] = pose_distance(pose_a[i], pose_b[i], params)


@wp.kernel
def compute_reward_distances(
    hand_pose: wp.array[wp.transform],
    back_pose: wp.array[wp.transform],
    grasp_pose: wp.array[wp.transform],
    target_pose: wp.array[wp.transform],
    params: DistanceParams,
    # outputs
    hand_distance: wp.array[wp.vec3],
    back_distance: wp.array[wp.vec3],
    target_distance: wp.array[wp.vec3],
):
    """The three distances of the reward: d, d_BACK and d_TGT, each (total, translation, rotation)."""
    i = wp.tid()
    grasp = grasp_pose[i]
    hand_distance[i] = pose_distance(hand_pose[i], grasp, params)
    back_distance[i] = pose_distance(back_pose[i], grasp, params)
    target_distance[i] = pose_distance(grasp, target_pose[i], params)


def launch_compute_pose_distances(
    *, pose_a: wp.array, pose_b: wp.array, params: DistanceParams, distance: wp.array
) -> None:
    """Launch :func:`compute_pose_distances`.

    Args:
        pose_a, pose_b: poses (p [m], q xyzw) in one frame, shape (world_count,).
        params: from :func:`distance_params_from_config`.
        distance: output (total, translation [m], rotation), ``wp.vec3``, shape (world_count,).
    """
    wp.launch(
        compute_pose_distances,
        dim=pose_a.shape[0],
        inputs=[pose_a, pose_b, params],
        outputs=[distance],
        device=pose_a.device,
    )


def launch_compute_reward_distances(
    *,
    hand_pose: wp.array,
    back_pose: wp.array,
    grasp_pose: wp.array,
    target_pose: wp.array,
    params: DistanceParams,
    hand_distance: wp.array,
    back_distance: wp.array,
    target_distance: wp.array,
) -> None:
    """Launch :func:`compute_reward_distances`.

    Args:
        hand_pose: receiver hand frame, ``wp.transform``, shape (world_count,).
        back_pose: receiver back frame, shape (world_count,).
        grasp_pose: object grasp frame, shape (world_count,).
        target_pose: receiver start tool pose (the manipulation target), shape (world_count,).
        params: from :func:`distance_params_from_config`.
        hand_distance: output d(hand, grasp), ``wp.vec3`` (total, translation [m], rotation).
        back_distance: output d(back, grasp).
        target_distance: output d(grasp, target).
    """
    wp.launch(
        compute_reward_distances,
        dim=hand_pose.shape[0],
        inputs=[hand_pose, back_pose, grasp_pose, target_pose, params],
        outputs=[hand_distance, back_distance, target_distance],
        device=hand_pose.device,
    )
