"""Device buffers of the handover env, allocated once (the captured step binds their addresses)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import warp as wp

from handover.assets.robots import HAND_JOINTS
from handover.sim.scene import HandoverScene
from handover.task.config import TaskConfig


@dataclass
class HandTables:
    """Receiver hand tables in the paper's joint order (ff, mf, rf, th; j0-j3), each of length 16."""

    coords: wp.array
    """Hand coordinate indices within a world, int32."""
    synergy_gain: wp.array
    """Joint increment per unit synergy action [rad], shape (3, 16): gain x ``synergy_step``."""
    synergy_mean: wp.array
    """Averaging weights of each synergy's joints (1/4 each), shape (3, 16)."""
    fixed: wp.array
    """True for joints held at ``fixed_q``, bool."""
    fixed_q: wp.array
    lower: wp.array
    """Joint limits [rad]; targets are clamped to them."""
    upper: wp.array

    @classmethod
    def build(cls, scene: HandoverScene, task: TaskConfig) -> HandTables:
        gain = np.zeros((3, len(HAND_JOINTS)), dtype=np.float32)
        mean = np.zeros_like(gain)
        for s, synergy in enumerate(task.synergies):
            for name, g in synergy.items():
                j = HAND_JOINTS.index(name)
                gain[s, j] = g * task.synergy_step
                mean[s, j] = 1.0 / len(synergy)
        fixed = np.array([n in task.hand_fixed_q for n in HAND_JOINTS])
        fixed_q = np.array([task.hand_fixed_q.get(n, 0.0) for n in HAND_JOINTS], dtype=np.float32)
        dofs = scene.receiver.hand_dofs
        lower = scene.model.joint_limit_lower.numpy()[dofs]
        upper = scene.model.joint_limit_upper.numpy()[dofs]
        outside = [n for n, f, q, lo, hi in zip(HAND_JOINTS, fixed, fixed_q, lower, upper, strict=True)
                   if f and not lo <= q <= hi]  # fmt: skip
        if outside:
            raise ValueError(f"task.hand_fixed_q: {outside} outside the joint range of this hand model")
        dev = scene.device
        return cls(
            coords=wp.array(scene.receiver.hand_coords.astype(np.int32), device=dev),
            synergy_gain=wp.array(gain, device=dev),
            synergy_mean=wp.array(mean, device=dev),
            fixed=wp.array(fixed, dtype=wp.bool, device=dev),
            fixed_q=wp.array(fixed_q, device=dev),
            lower=wp.array(lower.astype(np.float32), device=dev),
            upper=wp.array(upper.astype(np.float32), device=dev),
        )


@dataclass
class TaskFrames:
    """Per-world frames (receiver base frame, ``wp.transform``) and m_MAN distances [m], shape (N,)."""

    tool: wp.array
    hand: wp.array
    back: wp.array
    grasp: wp.array
    giver: wp.array
    """Giver palm."""
    target: wp.array
    """Manipulation target: the hand frame at the receiver's start pose."""
    robots_distance: wp.array
    object_distance: wp.array
    hand_distance: wp.array
    """d(hand, grasp), ``wp.vec3`` (total, translation [m], rotation)."""
    back_distance: wp.array
    target_distance: wp.array

    @classmethod
    def allocate(cls, n: int, device) -> TaskFrames:
        def poses():
            return wp.zeros(n, dtype=wp.transform, device=device)

        def floats(dtype=wp.float32):
            return wp.zeros(n, dtype=dtype, device=device)

        return cls(poses(), poses(), poses(), poses(), poses(), poses(), floats(), floats(), floats(wp.vec3),
                   floats(wp.vec3), floats(wp.vec3))  # fmt: skip


@dataclass
class EpisodeState:
    """Per-world episode bookkeeping, shape (N,) unless noted."""

    length: wp.array
    """Steps in the current episode, int64 (``episode_length_buf``)."""
    terms: wp.array
    """Reward terms summed over the episode, shape (N, len(REWARD_TERM_NAMES))."""
    grasp_step: wp.array
    """Step of the first grasp, -1 before it, int32."""
    count: wp.array
    """Episodes started, int32: with the world index it seeds the reset draw."""
    bank_index: wp.array
    """Reset bank entry of the current episode, int32."""
    slip_history: wp.array
    """The object centre in the giver palm frame over the last ``slip_window_steps`` steps, ``wp.vec3``, shape
    (slip_window_steps, N) (``handover.kernels.episode.track_giver_slip``)."""
    slipped: wp.array
    """The object has slipped through the giver's fingers this episode, bool."""

    @classmethod
    def allocate(cls, n: int, terms: int, device, *, slip_window_steps: int) -> EpisodeState:
        return cls(
            length=wp.zeros(n, dtype=wp.int64, device=device),
            terms=wp.zeros((n, terms), dtype=wp.float32, device=device),
            grasp_step=wp.full(n, -1, dtype=wp.int32, device=device),
            count=wp.zeros(n, dtype=wp.int32, device=device),
            bank_index=wp.zeros(n, dtype=wp.int32, device=device),
            slip_history=wp.zeros((slip_window_steps, n), dtype=wp.vec3, device=device),
            slipped=wp.zeros(n, dtype=wp.bool, device=device),
        )


@dataclass
class GiverMotion:
    """Moving-giver state (TASK.md §8), shape (N, ...)."""

    offset: wp.array
    """Palm target offset from home: position [m], roll, pitch, yaw [rad], shape (N, 6)."""
    velocity: wp.array
    """Linear [m/s] and angular [rad/s] velocity (world frame), shape (N, 6)."""
    target: wp.array
    """Palm target pose (world frame), ``wp.transform``."""
    jacobian: wp.array
    """Giver arm Jacobian, shape (N, 6, 6)."""

    @classmethod
    def allocate(cls, n: int, arm_joints: int, device) -> GiverMotion:
        return cls(
            offset=wp.zeros((n, 6), dtype=wp.float32, device=device),
            velocity=wp.zeros((n, 6), dtype=wp.float32, device=device),
            target=wp.zeros(n, dtype=wp.transform, device=device),
            jacobian=wp.zeros((n, 6, arm_joints), dtype=wp.float32, device=device),
        )
