"""Float64 dual-quaternion algebra, batched over the leading axis; quaternions (x, y, z, w)."""

from __future__ import annotations

import numpy as np


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of (..., 4) arrays in (x, y, z, w) order."""
    av, aw = a[..., :3], a[..., 3:]
    bv, bw = b[..., :3], b[..., 3:]
    v = aw * bv + bw * av + np.cross(av, bv)
    w = aw * bw - np.sum(av * bv, axis=-1, keepdims=True)
    return np.concatenate([v, w], axis=-1)


def quat_conj(q: np.ndarray) -> np.ndarray:
    return q * np.array([-1.0, -1.0, -1.0, 1.0])


def pure(t: np.ndarray) -> np.ndarray:
    """Pure quaternion (t, 0) of (..., 3) positions."""
    return np.concatenate([t, np.zeros((*t.shape[:-1], 1))], axis=-1)


def dq_from_pose(t: np.ndarray, q: np.ndarray) -> np.ndarray:
    """sigma = q + eps 1/2 (t, 0) q as (..., 8): primary then dual part."""
    return np.concatenate([q, 0.5 * quat_mul(pure(t), q)], axis=-1)


def dq_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    pa, da, pb, db = a[..., :4], a[..., 4:], b[..., :4], b[..., 4:]
    return np.concatenate([quat_mul(pa, pb), quat_mul(pa, db) + quat_mul(da, pb)], axis=-1)


def dq_conj(a: np.ndarray) -> np.ndarray:
    return np.concatenate([quat_conj(a[..., :4]), quat_conj(a[..., 4:])], axis=-1)


def dq_diff(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return dq_mul(dq_conj(a), b)


def dq_canonical(a: np.ndarray) -> np.ndarray:
    return np.where(a[..., 3:4] < 0.0, -a, a)


def dq_translation(a: np.ndarray) -> np.ndarray:
    return 2.0 * quat_mul(a[..., 4:], quat_conj(a[..., :4]))[..., :3]


DQ_IDENTITY = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0])


def compose_poses(t1, q1, t2, q2):
    """Pose T1 T2 (apply T2 in the frame of T1): (t1 + R1 t2, q1 q2)."""
    rotated = quat_mul(quat_mul(q1, pure(t2)), quat_conj(q1))[..., :3]
    return t1 + rotated, quat_mul(q1, q2)
