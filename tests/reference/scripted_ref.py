"""The scripted receiver's actions in float64 NumPy with scipy's rotations: the reference of the torch
``handover.scripted.ScriptedReceiver.act`` (the version it replaced)."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

APPROACH, CLOSE, CARRY = range(3)


def scripted_actions(c, obs: np.ndarray, hand_in_tool: np.ndarray, target: np.ndarray, translation_step: float,
                     rotation_step: float) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """(actions (N, 9), phases (N,)) of receiver ``c`` (its gains) from observations (N, 17, quaternions wxyz);
    ``hand_in_tool`` (7,) and ``target`` (N, 7) as (p, q xyzw)."""
    tool_p, tool_r = obs[:, 0:3], Rotation.from_quat(obs[:, [4, 5, 6, 3]])
    grasp_p, grasp_r = obs[:, 7:10], Rotation.from_quat(obs[:, [11, 12, 13, 10]])
    synergies = obs[:, 14:17]
    offset, in_tool_r = hand_in_tool[:3], Rotation.from_quat(hand_in_tool[3:])
    hand_p, hand_r = tool_p + tool_r.apply(offset), tool_r * in_tool_r

    aim_p = grasp_p + grasp_r.apply([0.0, c.grasp_shift, -c.finger_shift])
    hand_in_grasp = grasp_r.inv().apply(hand_p - aim_p)
    misalignment = np.maximum(np.linalg.norm(hand_in_grasp[:, 1:], axis=1) / c.position_tolerance,
                              (grasp_r.inv() * hand_r).magnitude() / c.rotation_tolerance)  # fmt: skip
    phase = np.full(len(obs), APPROACH)
    off_grasp_point = np.linalg.norm(hand_in_grasp - [-c.grasp_standoff, 0.0, 0.0], axis=1)
    ready = (off_grasp_point < c.close_tolerance) & (misalignment <= 1.0)
    phase[ready | (synergies[:, 0] > c.closing_flexion)] = CLOSE
    phase[(synergies[:, 0] >= c.closed_flexion) & (synergies[:, 1] >= c.settled_flexion)] = CARRY

    depth = np.clip((1.0 + c.funnel_width - misalignment) / c.funnel_width, 0.0, 1.0)
    behind = c.grasp_standoff + (1.0 - depth) * (c.pre_grasp_distance - c.grasp_standoff)
    goal_p = aim_p - behind[:, None] * grasp_r.apply([1.0, 0.0, 0.0])
    goal_q = grasp_r.as_quat()
    carry = phase == CARRY
    goal_p[carry] = target[carry, :3] + (hand_p - grasp_p)[carry]
    goal_q[carry] = target[carry, 3:]

    tool_goal_r = Rotation.from_quat(goal_q) * in_tool_r.inv()
    dp = tool_r.inv().apply(goal_p - tool_goal_r.apply(offset) - tool_p)
    dr = (tool_r.inv() * tool_goal_r).as_euler("xyz")
    arm = np.clip(c.gain * np.concatenate([dp / translation_step, dr / rotation_step], axis=1), -1.0, 1.0)
    arm[phase == CLOSE] = 0.0
    arm[phase == CARRY] *= c.carry_speed
    close = (phase != APPROACH)[:, None] | ((phase == APPROACH)[:, None] & (synergies < c.preshape))
    return np.concatenate([arm, close], axis=1), phase
