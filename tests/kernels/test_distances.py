"""Pose distances (dq l2/sum, euler, matrix) against the float64 reference and their invariants."""

from dataclasses import replace

import numpy as np
import pytest
import warp as wp
from reference import distances_ref as ref
from scipy.spatial.transform import Rotation

from handover.kernels import (
    RewardConfig,
    distance_params_from_config,
    launch_compute_pose_distances,
    launch_compute_reward_distances,
    quat_to_euler_xyz,
)

from ._helpers import BATCH, as_f32, random_poses, random_quats, transforms

TOL = {"rtol": 1e-5, "atol": 1e-5}
CONFIGS = {
    "dq-l2": RewardConfig(distance="dq", combine="l2"),
    "dq-sum": RewardConfig(distance="dq", combine="sum"),
    "euler-pi": RewardConfig(distance="euler", euler_range="pi"),
    "euler-two_pi": RewardConfig(distance="euler", euler_range="two_pi"),
    "matrix": RewardConfig(distance="matrix"),
}


@wp.kernel
def eval_euler(q: wp.array[wp.quat], euler_range: int, out: wp.array[wp.vec3]):
    i = wp.tid()
    out[i] = quat_to_euler_xyz(q[i], euler_range)


def distances(ta, qa, tb, qb, cfg, device):
    out = wp.zeros(len(ta), dtype=wp.vec3, device=device)
    launch_compute_pose_distances(
        pose_a=transforms(ta, qa, device),
        pose_b=transforms(tb, qb, device),
        params=distance_params_from_config(cfg),
        distance=out,
    )
    return out.numpy().astype(np.float64).T


def euler_angles(q, euler_range, device):
    out = wp.zeros(len(q), dtype=wp.vec3, device=device)
    wp.launch(
        eval_euler,
        dim=len(q),
        inputs=[wp.array(q.astype(np.float32), dtype=wp.quat, device=device), euler_range],
        outputs=[out],
        device=device,
    )
    return out.numpy().astype(np.float64)


def euler_regular(q, margin=1e-3):
    """Mask of rotations away from gimbal lock and from the +-pi / 0 wrap of roll and yaw.

    The Euler representation is discontinuous there, so float32 and float64 may land on
    different sides; the distance is not compared at those (measure-zero) inputs.
    """
    e = Rotation.from_quat(q).as_euler("xyz")
    away_lock = np.abs(np.abs(e[:, 1]) - np.pi / 2) > margin
    away_wrap = np.all(np.abs(np.abs(e) - np.pi) > margin, axis=1) & np.all(np.abs(e) > margin, axis=1)
    return away_lock & away_wrap


@pytest.mark.parametrize("name", CONFIGS)
def test_distance_matches_reference(name, rng, device):
    """Compare (total, translation, rotation) with the float64 reference on random pose pairs."""
    cfg = replace(
        CONFIGS[name],
        psi=float(rng.uniform(0.5, 3)),
        mu=float(rng.uniform(0.1, 1)),
        beta=float(rng.uniform(0.1, 1)),
    )
    ta, qa = random_poses(rng)
    tb, qb = random_poses(rng)
    # Include near-identical pairs, where the acos of the matrix form is ill-conditioned.
    close = rng.random(BATCH) < 0.25
    tb[close] = as_f32(ta[close] + rng.normal(scale=1e-3, size=(close.sum(), 3)))
    small = Rotation.from_rotvec(rng.normal(scale=1e-3, size=(close.sum(), 3)))
    qb[close] = as_f32((Rotation.from_quat(qa[close]) * small).as_quat())

    got = distances(ta, qa, tb, qb, cfg, device)
    expected = ref.pose_distance(ta, qa, tb, qb, cfg)
    keep = np.ones(BATCH, dtype=bool)
    if cfg.distance == "euler":
        keep = euler_regular(qa) & euler_regular(qb)
        assert keep.mean() > 0.9
    for part in range(3):
        np.testing.assert_allclose(got[part][keep], expected[part][keep], **TOL)


@pytest.mark.parametrize("euler_range", ["pi", "two_pi"])
def test_euler_angles_match_scipy_extrinsic_xyz(euler_range, rng, device):
    """Match scipy ``as_euler("xyz")`` (extrinsic X, then Y, then Z), optionally wrapped to [0, 2 pi)."""
    q = random_quats(rng)
    keep = euler_regular(q)
    got = euler_angles(q, ["pi", "two_pi"].index(euler_range), device)
    np.testing.assert_allclose(got[keep], ref.euler_xyz(q, euler_range)[keep], rtol=1e-5, atol=2e-5)


def test_euler_angles_analytic_case(device):
    """R = Rz(0.3) Ry(-0.4) Rx(0.5) has extrinsic XYZ angles (0.5, -0.4, 0.3)."""

    def axis_quat(axis, angle):
        q = np.zeros(4)
        q[axis] = np.sin(angle / 2)
        q[3] = np.cos(angle / 2)
        return q

    qx, qy, qz = axis_quat(0, 0.5), axis_quat(1, -0.4), axis_quat(2, 0.3)
    r = Rotation.from_quat(qz) * Rotation.from_quat(qy) * Rotation.from_quat(qx)
    got = euler_angles(r.as_quat()[None], 0, device)[0]
    np.testing.assert_allclose(got, [0.5, -0.4, 0.3], atol=1e-6)
    wrapped = euler_angles(r.as_quat()[None], 1, device)[0]
    np.testing.assert_allclose(wrapped, [0.5, 2 * np.pi - 0.4, 0.3], atol=1e-6)


@pytest.mark.parametrize("name", CONFIGS)
def test_distance_is_zero_on_self_and_positive_otherwise(name, rng, device):
    """Check d(x, x) = 0 and d(x, y) > 0 for distinct poses."""
    cfg = CONFIGS[name]
    t, q = random_poses(rng)
    same = distances(t, q, t, q, cfg, device)
    np.testing.assert_allclose(same, 0.0, rtol=0, atol=1e-5)
    tb, qb = random_poses(rng)
    other = distances(t, q, tb, qb, cfg, device)
    # Positive whenever the poses differ by more than float32 noise in translation or rotation.
    differ = (np.linalg.norm(t - tb, axis=1) > 1e-3) | (ref.relative_angle(q, qb) > 1e-3)
    assert differ.mean() > 0.99
    assert np.all(other[0][differ] > 1e-4)


@pytest.mark.parametrize("name", CONFIGS)
def test_distance_is_symmetric(name, rng, device):
    """All three distances are symmetric: d(a, b) = d(b, a)."""
    cfg = CONFIGS[name]
    ta, qa = random_poses(rng)
    tb, qb = random_poses(rng)
    np.testing.assert_allclose(
        distances(ta, qa, tb, qb, cfg, device), distances(tb, qb, ta, qa, cfg, device), rtol=1e-5, atol=1e-5
    )


@pytest.mark.parametrize("name", ["dq-l2", "dq-sum", "matrix"])
def test_distance_ignores_quaternion_sign(name, rng, device):
    """Flipping either quaternion's sign (same rotation) leaves dq and matrix distances unchanged."""
    cfg = CONFIGS[name]
    ta, qa = random_poses(rng)
    tb, qb = random_poses(rng)
    base = distances(ta, qa, tb, qb, cfg, device)
    for fa, fb in ((-1, 1), (1, -1), (-1, -1)):
        np.testing.assert_allclose(distances(ta, fa * qa, tb, fb * qb, cfg, device), base, rtol=0, atol=1e-6)


@pytest.mark.parametrize("combine", ["l2", "sum"])
def test_dq_closed_form(combine, rng, device):
    """Check d^2 = 4 sin^2(theta/4) + |dt|^2/4 (l2) and d = 2 sin(theta/4) + |dt|/2 (sum)."""
    ta, qa = random_poses(rng)
    tb, qb = random_poses(rng)
    total, trans, rot = distances(ta, qa, tb, qb, RewardConfig(distance="dq", combine=combine), device)
    theta = (Rotation.from_quat(qa).inv() * Rotation.from_quat(qb)).magnitude()
    dt = np.linalg.norm(ta - tb, axis=1)
    if combine == "l2":
        np.testing.assert_allclose(total**2, 4 * np.sin(theta / 4) ** 2 + dt**2 / 4, **TOL)
    else:
        np.testing.assert_allclose(total, 2 * np.sin(theta / 4) + dt / 2, **TOL)
    np.testing.assert_allclose(rot, 2 * np.sin(theta / 4), **TOL)
    np.testing.assert_allclose(trans, dt, **TOL)


def test_matrix_rotation_part_is_relative_angle(rng, device):
    """The matrix rotation part equals the relative angle, also for tiny angles where acos fails."""
    ta, qa = random_poses(rng)
    angle = np.concatenate([rng.uniform(0, np.pi, BATCH // 2), 10.0 ** rng.uniform(-5, -2, BATCH // 2)])
    axis = rng.normal(size=(BATCH, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    qb = as_f32((Rotation.from_quat(qa) * Rotation.from_rotvec(axis * angle[:, None])).as_quat())
    _, trans, theta = distances(ta, qa, ta, qb, RewardConfig(distance="matrix"), device)
    expected = (Rotation.from_quat(qa).inv() * Rotation.from_quat(qb)).magnitude()
    np.testing.assert_allclose(theta, expected, rtol=1e-4, atol=1e-6)
    np.testing.assert_allclose(trans, 0.0, atol=0)


def test_analytic_cases(device):
    """Table of hand-computed distances for a 0.3 m shift along x and a 90 degree turn about z."""
    ta = np.zeros((2, 3))
    qa = np.tile([0.0, 0.0, 0.0, 1.0], (2, 1))
    tb = np.array([[0.3, 0.0, 0.0], [0.0, 0.0, 0.0]])
    qb = np.array([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)]])
    s = 2 * np.sin(np.pi / 8)
    table = {
        "dq-l2": ([0.15, s], [0.3, 0.0], [0.0, s]),
        "dq-sum": ([0.15, s], [0.3, 0.0], [0.0, s]),
        "euler-pi": ([2.1 * 0.3, 0.32 * np.pi / 2], [0.3, 0.0], [0.0, np.pi / 2]),
        "matrix": ([2.1 * 0.3, 0.32 * np.pi / 2], [0.3, 0.0], [0.0, np.pi / 2]),
    }
    for name, expected in table.items():
        np.testing.assert_allclose(
            distances(ta, qa, tb, qb, CONFIGS[name], device), expected, atol=1e-6, err_msg=name
        )


@pytest.mark.parametrize("name", ["dq-l2", "euler-pi", "matrix"])
def test_reward_distances_kernel(name, rng, device):
    """compute_reward_distances gives d(hand, grasp), d(back, grasp) and d(grasp, target)."""
    cfg = CONFIGS[name]
    poses = [random_poses(rng) for _ in range(4)]
    out = [wp.zeros(BATCH, dtype=wp.vec3, device=device) for _ in range(3)]
    hand, back, grasp, target = (transforms(t, q, device) for t, q in poses)
    launch_compute_reward_distances(
        hand_pose=hand,
        back_pose=back,
        grasp_pose=grasp,
        target_pose=target,
        params=distance_params_from_config(cfg),
        hand_distance=out[0],
        back_distance=out[1],
        target_distance=out[2],
    )
    pairs = [(poses[0], poses[2]), (poses[1], poses[2]), (poses[2], poses[3])]
    for got, ((ta, qa), (tb, qb)) in zip(out, pairs, strict=True):
        keep = np.ones(BATCH, dtype=bool)
        if cfg.distance == "euler":
            keep = euler_regular(qa) & euler_regular(qb)
        expected = np.stack(ref.pose_distance(ta, qa, tb, qb, cfg), axis=1)
        np.testing.assert_allclose(got.numpy()[keep], expected[keep], **TOL)
