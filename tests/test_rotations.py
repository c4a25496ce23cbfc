"""``handover.rotations`` against scipy's float64 rotations on random quaternions, and its invariants."""

import numpy as np
import pytest
import torch
from scipy.spatial.transform import Rotation

from handover import rotations as rot

N = 1000


@pytest.fixture
def quats() -> tuple[Rotation, Rotation]:
    return Rotation.random(N, random_state=0), Rotation.random(N, random_state=1)


def _t(r: Rotation) -> torch.Tensor:
    return torch.tensor(r.as_quat())


def _same_rotation(q: torch.Tensor, r: Rotation) -> None:
    """q and r are the same rotations (either sign of each quaternion)."""
    dots = (q.numpy() * r.as_quat()).sum(axis=1)
    np.testing.assert_allclose(np.abs(dots), 1.0, rtol=0, atol=1e-12)


def test_products_inverses_and_rotated_vectors_match_scipy(quats):
    a, b = quats
    _same_rotation(rot.quat_mul(_t(a), _t(b)), a * b)
    _same_rotation(rot.quat_conj(_t(a)), a.inv())
    v = np.random.default_rng(2).normal(size=(N, 3))
    np.testing.assert_allclose(rot.quat_apply(_t(a), torch.tensor(v)).numpy(), a.apply(v), rtol=0, atol=1e-12)
    # One row broadcasts against a batch, on either side.
    one = torch.tensor(b[:1].as_quat())
    _same_rotation(rot.quat_mul(one, _t(a)), b[0] * a)
    np.testing.assert_allclose(rot.quat_apply(_t(a), torch.tensor(v[:1])).numpy(), a.apply(v[0]), rtol=0, atol=1e-12)


def test_angle_matches_scipy_and_ignores_the_sign(quats):
    a, _ = quats
    q = _t(a)
    np.testing.assert_allclose(rot.quat_angle(q).numpy(), a.magnitude(), rtol=0, atol=1e-12)
    torch.testing.assert_close(rot.quat_angle(-q), rot.quat_angle(q), rtol=0, atol=1e-12)
    assert float(rot.quat_angle(torch.tensor([[0.0, 0.0, 0.0, -1.0]]))) == 0.0  # -identity is the identity


def test_euler_xyz_matches_scipy_and_rebuilds_the_rotation(quats):
    a, _ = quats
    q = _t(a)
    euler = rot.euler_xyz(q)
    np.testing.assert_allclose(euler.numpy(), a.as_euler("xyz"), rtol=0, atol=1e-9)
    torch.testing.assert_close(rot.euler_xyz(-q), euler, rtol=0, atol=1e-12)
    _same_rotation(torch.tensor(Rotation.from_euler("xyz", euler.numpy()).as_quat()), a)


def test_normalize_keeps_the_rotation(quats):
    a, _ = quats
    scaled = _t(a) * torch.tensor(np.random.default_rng(3).uniform(0.5, 2.0, (N, 1)))
    unit = rot.normalize(scaled)
    np.testing.assert_allclose(torch.linalg.vector_norm(unit, dim=1).numpy(), 1.0, rtol=0, atol=1e-15)
    _same_rotation(unit, a)
