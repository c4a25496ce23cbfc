"""Batched rotations in PyTorch, for the code that runs beside the Warp kernels on their device: the
scripted receiver and the reward bench's baseline. Quaternions (x, y, z, w), as in Warp and scipy; batches
(N, 4) and (N, 3), where a (1, 4) or (1, 3) row broadcasts. Inputs are taken as unit quaternions (``normalize`` first
where they may not be)."""

from __future__ import annotations

import torch


def normalize(q: torch.Tensor) -> torch.Tensor:
    """Unit quaternions of the same rotations."""
    return q / torch.linalg.vector_norm(q, dim=-1, keepdim=True)


def quat_mul(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Hamilton product: the rotation b, then a."""
    av, aw = a[..., :3], a[..., 3:]
    bv, bw = b[..., :3], b[..., 3:]
    v = aw * bv + bw * av + torch.linalg.cross(av, bv, dim=-1)
    w = aw * bw - (av * bv).sum(dim=-1, keepdim=True)
    return torch.cat([v, w], dim=-1)


def quat_conj(q: torch.Tensor) -> torch.Tensor:
    """The inverse rotation of a unit quaternion."""
    return torch.cat([-q[..., :3], q[..., 3:]], dim=-1)


def quat_apply(q: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """The vectors v rotated by q (scipy's ``Rotation.apply``)."""
    qv, qw = q[..., :3], q[..., 3:]
    t = 2.0 * torch.linalg.cross(qv, v, dim=-1)
    return v + qw * t + torch.linalg.cross(qv, t, dim=-1)


def quat_angle(q: torch.Tensor) -> torch.Tensor:
    """Rotation angle in [0, pi] (scipy's ``Rotation.magnitude``): either sign of q gives the same."""
    return 2.0 * torch.atan2(torch.linalg.vector_norm(q[..., :3], dim=-1), q[..., 3].abs())


def euler_xyz(q: torch.Tensor) -> torch.Tensor:
    """Extrinsic XYZ Euler angles (roll, pitch, yaw), each in [-pi, pi]: scipy's ``as_euler("xyz")`` away from
    pitch +-pi/2, where roll and yaw are not defined one by one."""
    x, y, z, w = q.unbind(-1)
    r00 = w * w + x * x - y * y - z * z
    r10 = 2.0 * (x * y + w * z)
    r20 = 2.0 * (x * z - w * y)
    r21 = 2.0 * (y * z + w * x)
    r22 = w * w - x * x - y * y + z * z
    pitch = torch.atan2(-r20, torch.sqrt(r00 * r00 + r10 * r10))
    return torch.stack([torch.atan2(r21, r22), pitch, torch.atan2(r10, r00)], dim=-1)
