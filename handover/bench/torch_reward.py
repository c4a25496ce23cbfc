"""Plain PyTorch version of the reward step of ``handover.kernels``, the baseline of the kernel bench.

Same maths, batched over worlds as tensors: contacts from forces, the three pose distances and
the phased reward with its per-world state. Quaternions (x, y, z, w); poses as (t (N, 3), q (N, 4)).
"""

from __future__ import annotations

import math

import torch

from handover import rotations
from handover.kernels.config import CONTACT_WEIGHT_SCALE, RewardConfig


def dq_distance(ta, qa, tb, qb, combine: str):
    """(total, ||t_a - t_b||, ||P(sigma_diff) - I||) of the DQ distance."""
    zero = torch.zeros_like(ta[:, :1])
    da = 0.5 * rotations.quat_mul(torch.cat([ta, zero], 1), qa)
    db = 0.5 * rotations.quat_mul(torch.cat([tb, zero], 1), qb)
    qa_conj = rotations.quat_conj(qa)
    p = rotations.quat_mul(qa_conj, qb)
    d = rotations.quat_mul(qa_conj, db) + rotations.quat_mul(rotations.quat_conj(da), qb)
    sign = torch.where(p[:, 3:] < 0, -1.0, 1.0)
    p = p * sign
    d = d * sign
    rot = torch.sqrt((p[:, 3] - 1.0) ** 2 + (p[:, :3] ** 2).sum(1))
    dual = torch.linalg.vector_norm(d, dim=1)
    total = torch.sqrt(rot**2 + dual**2) if combine == "l2" else rot + dual
    return total, torch.linalg.vector_norm(ta - tb, dim=1), rot


def euler_xyz(q: torch.Tensor, euler_range: str) -> torch.Tensor:
    """Extrinsic XYZ Euler angles (roll, pitch, yaw) of (N, 4) xyzw quaternions, in ``euler_range``."""
    e = rotations.euler_xyz(q)
    return torch.remainder(e, 2.0 * math.pi) if euler_range == "two_pi" else e


def pose_distance(ta, qa, tb, qb, cfg: RewardConfig):
    """(total, translation, rotation) of the distance selected by ``cfg.distance``."""
    if cfg.distance == "dq":
        return dq_distance(ta, qa, tb, qb, cfg.combine)
    trans = torch.linalg.vector_norm(ta - tb, dim=1)
    if cfg.distance == "euler":
        rot = torch.linalg.vector_norm(euler_xyz(qa, cfg.euler_range) - euler_xyz(qb, cfg.euler_range), dim=1)
        return cfg.psi * trans + cfg.mu * rot, trans, rot
    theta = rotations.quat_angle(rotations.quat_mul(rotations.quat_conj(qa), qb))
    return cfg.psi * trans + cfg.beta * theta, trans, theta


class TorchReward:
    """Reward state and step for ``world_count`` worlds on one torch device."""

    def __init__(self, cfg: RewardConfig, weight_units, thumb_mask, world_count: int, device: str):
        self.cfg = cfg
        self.units = torch.as_tensor(weight_units, dtype=torch.int32, device=device)
        self.thumb = torch.as_tensor(thumb_mask, dtype=torch.bool, device=device)
        self.prev = torch.full((world_count,), float("nan"), device=device)
        self.grasped = torch.zeros(world_count, dtype=torch.bool, device=device)
        self.grasp_paid = torch.zeros_like(self.grasped)
        self.success_paid = torch.zeros_like(self.grasped)
        self.slip_paid = torch.zeros_like(self.grasped)
        self.phase = torch.zeros(world_count, dtype=torch.int32, device=device)

    def reset(self, mask: torch.Tensor, hand_distance: torch.Tensor) -> None:
        self.prev = torch.where(mask, hand_distance, self.prev)
        self.grasped &= ~mask
        self.grasp_paid &= ~mask
        self.success_paid &= ~mask
        self.slip_paid &= ~mask
        self.phase = torch.where(mask, 0, self.phase).to(torch.int32)

    def step(self, hand, back, grasp, target, robots_distance, object_distance, force, success, slipped):
        """Returns (reward (N,), terms (N, 6), hand distance (N, 3)); updates the state."""
        cfg = self.cfg
        contact = force > cfg.contact_force_threshold
        units = contact.to(torch.int32) * self.units
        total_units = units.sum(1)
        nonthumb_units = units[:, ~self.thumb].sum(1)
        count = contact.sum(1)
        grasp_now = contact[:, self.thumb].any(1) & (nonthumb_units > cfg.grasp_threshold_units)
        contact_term = total_units.to(torch.float32) / CONTACT_WEIGHT_SCALE

        d_hand = pose_distance(*hand, *grasp, cfg)
        d = d_hand[0]
        d_back = pose_distance(*back, *grasp, cfg)[0]
        d_tgt = pose_distance(*grasp, *target, cfg)[0]

        m_man = (robots_distance > object_distance) & (d_back > d)
        approaching = d < self.prev
        grasped = self.grasped | grasp_now
        m = torch.where(approaching & m_man, 1.0, -1.0)
        approach = m * torch.exp(-cfg.k * d) / (1.0 + count)
        approach = torch.where(m_man, approach, approach / cfg.not_maneuver_divisor)
        approach = torch.where(grasped, 0.0, approach)
        paid = grasped & (grasp_now | (not cfg.manipulation_needs_hold))
        manipulation = torch.where(paid, cfg.alpha * torch.exp(-cfg.k * d_tgt), 0.0)
        grasp_bonus = torch.where(grasped & ~self.grasp_paid, cfg.grasp_bonus, 0.0)
        earned = ~slipped if cfg.success_bonus_needs_clean else torch.ones_like(success)
        success_bonus = torch.where(success & ~self.success_paid & earned, cfg.success_bonus, 0.0)
        slip_penalty = torch.where(slipped & ~self.slip_paid, -cfg.slip_penalty, 0.0)

        self.grasp_paid |= grasped
        self.success_paid |= success
        self.slip_paid |= slipped
        self.phase = torch.where(grasped, 3, torch.where(count > 0, 2, torch.where(m_man, 1, 0))).to(
            torch.int32
        )
        self.grasped = grasped
        self.prev = d
        terms = torch.stack([approach, contact_term, manipulation, grasp_bonus, success_bonus, slip_penalty], 1)
        return terms.sum(1), terms, torch.stack(d_hand, 1)
