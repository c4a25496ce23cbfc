"""Dual-quaternion functions against the float64 reference and algebraic invariants."""

import numpy as np
import warp as wp
from reference import dual_quat_ref as ref

from handover.kernels import (
    dq_canonical,
    dq_conjugate,
    dq_difference,
    dq_dual,
    dq_from_parts,
    dq_from_pose,
    dq_from_transform,
    dq_identity,
    dq_mul,
    dq_norm_l2,
    dq_primary,
    dq_to_transform,
    dq_translation,
    dualquat,
)

from ._helpers import BATCH, as_f32, random_poses, transforms

TOL = {"rtol": 1e-5, "atol": 1e-6}


@wp.kernel
def eval_pose_funcs(
    pose: wp.array[wp.transform],
    # outputs
    sigma: wp.array[dualquat],
    sigma_from_pose: wp.array[dualquat],
    primary: wp.array[wp.quat],
    dual: wp.array[wp.quat],
    translation: wp.array[wp.vec3],
    back: wp.array[wp.transform],
):
    i = wp.tid()
    s = dq_from_transform(pose[i])
    sigma[i] = s
    sigma_from_pose[i] = dq_from_pose(
        wp.transform_get_translation(pose[i]), wp.transform_get_rotation(pose[i])
    )
    primary[i] = dq_primary(s)
    dual[i] = dq_dual(s)
    translation[i] = dq_translation(s)
    back[i] = dq_to_transform(s)


@wp.kernel
def eval_algebra(
    a: wp.array[dualquat],
    b: wp.array[dualquat],
    # outputs
    product: wp.array[dualquat],
    difference: wp.array[dualquat],
    conjugate: wp.array[dualquat],
    canonical: wp.array[dualquat],
    norm: wp.array[float],
    left_identity: wp.array[dualquat],
    right_identity: wp.array[dualquat],
    reassembled: wp.array[dualquat],
):
    i = wp.tid()
    product[i] = dq_mul(a[i], b[i])
    difference[i] = dq_difference(a[i], b[i])
    conjugate[i] = dq_conjugate(a[i])
    canonical[i] = dq_canonical(a[i])
    norm[i] = dq_norm_l2(a[i])
    left_identity[i] = dq_mul(dq_identity(), a[i])
    right_identity[i] = dq_mul(a[i], dq_identity())
    reassembled[i] = dq_from_parts(dq_primary(a[i]), dq_dual(a[i]))


def _pose_funcs(t, q, device):
    n = len(t)
    out = {
        "sigma": wp.zeros(n, dtype=dualquat, device=device),
        "sigma_from_pose": wp.zeros(n, dtype=dualquat, device=device),
        "primary": wp.zeros(n, dtype=wp.quat, device=device),
        "dual": wp.zeros(n, dtype=wp.quat, device=device),
        "translation": wp.zeros(n, dtype=wp.vec3, device=device),
        "back": wp.zeros(n, dtype=wp.transform, device=device),
    }
    wp.launch(
        eval_pose_funcs, dim=n, inputs=[transforms(t, q, device)], outputs=list(out.values()), device=device
    )
    return {k: v.numpy().astype(np.float64) for k, v in out.items()}


def _algebra(a, b, device):
    n = len(a)
    names = ("product", "difference", "conjugate", "canonical", "norm", "left", "right", "reassembled")
    out = {k: wp.zeros(n, dtype=float if k == "norm" else dualquat, device=device) for k in names}
    wa = wp.array(a.astype(np.float32), dtype=dualquat, device=device)
    wb = wp.array(b.astype(np.float32), dtype=dualquat, device=device)
    wp.launch(eval_algebra, dim=n, inputs=[wa, wb], outputs=list(out.values()), device=device)
    return {k: v.numpy().astype(np.float64) for k, v in out.items()}


def _dq(t, q):
    return ref.dq_from_pose(t, q)


def test_from_transform_matches_reference_and_is_unit(rng, device):
    """Build sigma = q_r + eps 1/2 q_t q_r from poses; check parts and the unit conditions."""
    t, q = random_poses(rng)
    got = _pose_funcs(t, q, device)
    expected = _dq(t, q)
    np.testing.assert_allclose(got["sigma"], expected, **TOL)
    np.testing.assert_allclose(got["sigma_from_pose"], got["sigma"], rtol=0, atol=0)
    np.testing.assert_allclose(got["primary"], q, rtol=0, atol=0)
    np.testing.assert_allclose(got["dual"], expected[:, 4:], **TOL)
    # Unit dual quaternion: |P| = 1 and <P, D> = 0 (sigma sigma* = I).
    np.testing.assert_allclose(np.linalg.norm(got["primary"], axis=1), 1.0, atol=1e-6)
    np.testing.assert_allclose(np.sum(got["primary"] * got["dual"], axis=1), 0.0, atol=1e-6)
    # The 8-component norm of a pose is sqrt(1 + |t|^2 / 4), not 1.
    np.testing.assert_allclose(
        np.linalg.norm(got["sigma"], axis=1), np.sqrt(1.0 + 0.25 * np.sum(t * t, axis=1)), **TOL
    )


def test_translation_round_trip(rng, device):
    """Recover the pose from sigma: t = 2 D P*."""
    t, q = random_poses(rng)
    got = _pose_funcs(t, q, device)
    np.testing.assert_allclose(got["translation"], t, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(got["back"][:, :3], t, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(got["back"][:, 3:], q, rtol=0, atol=0)


def test_translation_convention_is_common_frame(device):
    """Check q_t q_r (not paper eq. 4's q_r q_t): a pure translation stays untouched by the rotation."""
    t = np.array([[1.0, 0.0, 0.0]])
    q = np.array([[0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)]])  # 90 deg about z
    got = _pose_funcs(t, q, device)
    # 1/2 q_t q_r with q_t = i, q_r = (cos 45) + (sin 45) k: 1/2 (cos45 i - sin45 j).
    expected_dual = 0.5 * np.array([np.cos(np.pi / 4), -np.sin(np.pi / 4), 0.0, 0.0])
    np.testing.assert_allclose(got["dual"][0], expected_dual, atol=1e-7)
    np.testing.assert_allclose(got["translation"][0], t[0], atol=1e-7)


def test_algebra_matches_reference(rng, device):
    """Compare mul, difference, conjugate, canonical, 8-norm and part access on random 8-vectors."""
    a = as_f32(rng.normal(size=(BATCH, 8)))
    b = as_f32(rng.normal(size=(BATCH, 8)))
    got = _algebra(a, b, device)
    np.testing.assert_allclose(got["product"], ref.dq_mul(a, b), **TOL)
    np.testing.assert_allclose(got["difference"], ref.dq_diff(a, b), **TOL)
    np.testing.assert_allclose(got["conjugate"], ref.dq_conj(a), rtol=0, atol=0)
    np.testing.assert_allclose(got["canonical"], ref.dq_canonical(a), rtol=0, atol=0)
    np.testing.assert_allclose(got["norm"], np.linalg.norm(a, axis=1), **TOL)
    np.testing.assert_allclose(got["left"], a, rtol=0, atol=0)
    np.testing.assert_allclose(got["right"], a, rtol=0, atol=0)
    np.testing.assert_allclose(got["reassembled"], a, rtol=0, atol=0)
    assert np.all(got["canonical"][:, 3] >= 0.0)


def test_mul_composes_poses(rng, device):
    """Check dq(T1) (x) dq(T2) = dq(T1 T2)."""
    t1, q1 = random_poses(rng)
    t2, q2 = random_poses(rng)
    got = _algebra(_dq(t1, q1), _dq(t2, q2), device)
    t12, q12 = ref.compose_poses(t1, q1, t2, q2)
    np.testing.assert_allclose(got["product"], _dq(t12, q12), **TOL)


def test_difference_is_relative_pose_and_identity_on_self(rng, device):
    """Check sigma_a* (x) sigma_b = dq(T_a^-1 T_b), sigma* (x) sigma = I and sigma (x) sigma* = I."""
    ta, qa = random_poses(rng)
    tb, qb = random_poses(rng)
    sa, sb = _dq(ta, qa), _dq(tb, qb)
    got = _algebra(sa, sb, device)
    rel_q = ref.quat_mul(ref.quat_conj(qa), qb)
    rel_t = ref.quat_mul(ref.quat_mul(ref.quat_conj(qa), ref.pure(tb - ta)), qa)[:, :3]
    np.testing.assert_allclose(got["difference"], _dq(rel_t, rel_q), **TOL)

    self_diff = _algebra(sa, sa, device)
    identity = np.broadcast_to(ref.DQ_IDENTITY, sa.shape)
    np.testing.assert_allclose(self_diff["difference"], identity, rtol=0, atol=1e-6)
    inverse_right = _algebra(sa, ref.dq_conj(sa), device)
    np.testing.assert_allclose(inverse_right["product"], identity, rtol=0, atol=1e-6)


def test_canonical_picks_nonnegative_real_part(rng, device):
    """Flip sigma to the cover with P.w >= 0 and keep it otherwise."""
    t, q = random_poses(rng)
    sigma = _dq(t, q)
    got = _algebra(sigma, sigma, device)["canonical"]
    sign = np.where(q[:, 3] < 0.0, -1.0, 1.0)[:, None]
    np.testing.assert_array_equal(got, sign * sigma.astype(np.float32))
    assert np.all(got[:, 3] >= 0.0)
