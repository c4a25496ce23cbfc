"""Carry out of the giver's palm first, a prototype: ``python exit_first.py CLEAR OBJECT [OVERRIDES...]``.

``carry_direction.py`` found the cylinder's drops after the grasp where the receiver carries across the giver's
palm and none where it carries along the palm's x (out of the palm). Here the scripted receiver, once it
carries, first moves the grasp frame along the giver palm's x (the env's giver pose: the policy does not observe
it) with the grasp frame's orientation held, until the grasp frame is CLEAR [m] out from where it was at reset;
then to the target as before. The first episode in each of 192 worlds (the draws of ``scripted_endings.py``)."""

import collections
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, first_episode_labels

from handover import rotations as rot
from handover import scripted

clear, object_name, overrides = float(sys.argv[1]), sys.argv[2], sys.argv[3:]
_, env, receiver = expert_env(object_name, overrides, worlds=192)
views = env.task_views()
out_of_palm = rot.quat_apply(views["giver"][:, 3:].double(), torch.tensor([[1.0, 0.0, 0.0]], dtype=torch.float64))
start = {}
hand_goal = scripted.ScriptedReceiver._hand_goal


def exit_first_hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target):
    start.setdefault("grasp_p", grasp_p.clone())  # the first call is the reset step of every world's first episode
    out = ((grasp_p - start["grasp_p"]) * out_of_palm).sum(1, keepdim=True)
    exiting = out < clear
    target = target.clone().double()
    target[:, :3] = torch.where(exiting, grasp_p + (clear - out + 0.02) * out_of_palm, target[:, :3])
    target[:, 3:] = torch.where(exiting, grasp_q, target[:, 3:])
    return hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target)


scripted.ScriptedReceiver._hand_goal = exit_first_hand_goal
labels = first_episode_labels(env, scripted.ScriptedPolicy(env, receiver))
print(f"clear {clear}", object_name, overrides, dict(sorted(collections.Counter(labels).items())))
