"""Float64 pose distances of TASK.md §6, using SciPy rotations for the Euler and matrix forms.

Each function takes positions (N, 3) and quaternions (N, 4, xyzw) of two poses and returns
(total, translation, rotation), each of shape (N,).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from reference.dual_quat_ref import DQ_IDENTITY, dq_canonical, dq_diff, dq_from_pose


def translation(ta, tb):
    return np.linalg.norm(ta - tb, axis=-1)


def dq_distance(ta, qa, tb, qb, combine: str):
    diff = dq_canonical(dq_diff(dq_from_pose(ta, qa), dq_from_pose(tb, qb)))
    rot = np.linalg.norm(diff[:, :4] - DQ_IDENTITY[:4], axis=-1)
    dual = np.linalg.norm(diff[:, 4:], axis=-1)
    if combine == "l2":
        total = np.linalg.norm(diff - DQ_IDENTITY, axis=-1)
    elif combine == "sum":
        total = rot + dual
    else:
        raise ValueError(combine)
    return total, translation(ta, tb), rot


def relative_angle(qa, qb):
    """theta = acos(clamp((tr(Ra^T Rb) - 1) / 2)) from rotation matrices, float64."""
    ra = Rotation.from_quat(qa).as_matrix()
    rb = Rotation.from_quat(qb).as_matrix()
    trace = np.einsum("nji,nji->n", ra, rb)  # tr(Ra^T Rb)
    return np.arccos(np.clip((trace - 1.0) / 2.0, -1.0, 1.0))


def euler_xyz(q, euler_range: str):
    """Extrinsic XYZ angles (roll, pitch, yaw), scipy's lowercase "xyz" sequence."""
    e = Rotation.from_quat(q).as_euler("xyz")
    if euler_range == "two_pi":
        e = np.mod(e, 2.0 * np.pi)
    return e


def euler_distance(ta, qa, tb, qb, psi, mu, euler_range: str):
    rot = np.linalg.norm(euler_xyz(qa, euler_range) - euler_xyz(qb, euler_range), axis=-1)
    trans = translation(ta, tb)
    return psi * trans + mu * rot, trans, rot


def matrix_distance(ta, qa, tb, qb, psi, beta):
    theta = relative_angle(qa, qb)
    trans = translation(ta, tb)
    return psi * trans + beta * theta, trans, theta


def pose_distance(ta, qa, tb, qb, cfg):
    """Dispatch on a RewardConfig-like object (distance, combine, euler_range, psi, mu, beta)."""
    if cfg.distance == "dq":
        return dq_distance(ta, qa, tb, qb, cfg.combine)
    if cfg.distance == "euler":
        return euler_distance(ta, qa, tb, qb, cfg.psi, cfg.mu, cfg.euler_range)
    if cfg.distance == "matrix":
        return matrix_distance(ta, qa, tb, qb, cfg.psi, cfg.beta)
    raise ValueError(cfg.distance)
