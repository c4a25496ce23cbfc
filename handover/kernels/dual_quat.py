"""Dual-quaternion algebra on Warp quaternions.

Layout (see docs/conventions.md): a dual quaternion sigma = P + eps D is a :data:`dualquat`, an
8-vector ``(P.x, P.y, P.z, P.w, D.x, D.y, D.z, D.w)``; both parts use Warp's (x, y, z, w) order.
A pose (t, q_r), t a position in a common frame, maps to ``sigma = q_r + eps 1/2 q_t q_r`` with
q_t = (t, 0) the pure quaternion of t (TASK.md §6). Paper eq. 4 writes ``q_r q_t``, which is the
same pose only if t is expressed in the rotated frame; our positions are in a common frame.

All functions are ``@wp.func``; they run per thread inside kernels, on CPU and CUDA. Inputs are
not renormalised: quaternions must be unit quaternions.
"""

from __future__ import annotations

import warp as wp

dualquat = wp.types.vector(length=8, dtype=wp.float32)
"""Dual quaternion ``(P.x, P.y, P.z, P.w, D.x, D.y, D.z, D.w)``, float32."""


@wp.func
def quat_conjugate(q: wp.quat) -> wp.quat:
    """Quaternion conjugate (-x, -y, -z, w); the inverse of a unit quaternion."""
    return wp.quat(-q[0], -q[1], -q[2], q[3])


@wp.func
def dq_from_parts(primary: wp.quat, dual: wp.quat) -> dualquat:
    """Assemble ``primary + eps dual``."""
    return dualquat(primary[0], primary[1], primary[2], primary[3], dual[0], dual[1], dual[2], dual[3])


@wp.func
def dq_primary(a: dualquat) -> wp.quat:
    """Primary (real) part P(a), the rotation."""
    return wp.quat(a[0], a[1], a[2], a[3])


@wp.func
def dq_dual(a: dualquat) -> wp.quat:
    """Dual part D(a); for a pose, 1/2 q_t q_r [m]."""
    return wp.quat(a[4], a[5], a[6], a[7])


@wp.func
def dq_identity() -> dualquat:
    """Identity I = (0, 0, 0, 1) + eps 0."""
    return dualquat(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0)


@wp.func
def dq_from_pose(position: wp.vec3, rotation: wp.quat) -> dualquat:
    """sigma = q_r + eps 1/2 q_t q_r for position t [m] and unit rotation q_r (sign kept as given)."""
    q_t = wp.quat(position[0], position[1], position[2], 0.0)
    return dq_from_parts(rotation, 0.5 * (q_t * rotation))


@wp.func
def dq_from_transform(pose: wp.transform) -> dualquat:
    """:func:`dq_from_pose` of a ``wp.transform`` (p [m], q)."""
    return dq_from_pose(wp.transform_get_translation(pose), wp.transform_get_rotation(pose))


@wp.func
def dq_translation(a: dualquat) -> wp.vec3:
    """Position of a unit dual quaternion: q_t = 2 D P* [m]."""
    q_t = 2.0 * (dq_dual(a) * quat_conjugate(dq_primary(a)))
    return wp.vec3(q_t[0], q_t[1], q_t[2])


@wp.func
def dq_to_transform(a: dualquat) -> wp.transform:
    """Inverse of :func:`dq_from_transform` for unit dual quaternions."""
    return wp.transform(dq_translation(a), dq_primary(a))


@wp.func
def dq_mul(a: dualquat, b: dualquat) -> dualquat:
    """Product a (x) b = P_a P_b + eps (P_a D_b + D_a P_b); composes the pose b after a."""
    pa = dq_primary(a)
    pb = dq_primary(b)
    return dq_from_parts(pa * pb, pa * dq_dual(b) + dq_dual(a) * pb)


@wp.func
def dq_conjugate(a: dualquat) -> dualquat:
    """Quaternion conjugate of both parts, P* + eps D* (paper Table I); the inverse of a unit a."""
    return dq_from_parts(quat_conjugate(dq_primary(a)), quat_conjugate(dq_dual(a)))


@wp.func
def dq_difference(a: dualquat, b: dualquat) -> dualquat:
    """sigma_diff = a* (x) b: the pose of b seen from a; the identity when a and b are one pose."""
    return dq_mul(dq_conjugate(a), b)


@wp.func
def dq_canonical(a: dualquat) -> dualquat:
    """The representative of {a, -a} (same pose) whose real part P.w is >= 0."""
    if a[3] < 0.0:
        return -a
    return a


@wp.func
def dq_norm_l2(a: dualquat) -> float:
    """Euclidean norm over the 8 components [-]."""
    return wp.length(a)
