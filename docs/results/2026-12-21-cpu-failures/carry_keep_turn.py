"""The scripted receiver turning only part of the way to the target's orientation while it carries:
``python carry_keep_turn.py MIX OBJECT [overrides]`` (MIX 1: the target's orientation, as the receiver does;
0: the grasp frame's own, no turn; 192 worlds, each world's first episode, endings as in prototype.py)."""

import sys

import torch
from prototype import carry_to, expert_env, first_episode_endings

from handover import rotations as rot
from handover.scripted import ScriptedPolicy

mix = float(sys.argv[1])


def part_turned(target, grasp_q):
    # normalised linear blend of the two orientations, the grasp frame's sign matched to the target's
    target_q = rot.normalize(target[:, 3:])
    sign = torch.sign((target_q * grasp_q).sum(1, keepdim=True))
    target[:, 3:] = rot.normalize(mix * target_q + (1.0 - mix) * sign * grasp_q)
    return target


carry_to(part_turned)
_, env, receiver = expert_env(sys.argv[2], sys.argv[3:], worlds=192)
endings = first_episode_endings(env, ScriptedPolicy(env, receiver))
print(sys.argv[1:], dict(sorted(endings.items())))
