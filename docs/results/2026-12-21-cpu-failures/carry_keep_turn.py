"""The scripted receiver turning only part of the way to the target's orientation while it carries:
``python carry_keep_turn.py MIX OBJECT [overrides]`` (MIX 1: the target's orientation, as the receiver does;
0: the grasp frame's own, no turn; 192 worlds, each world's first episode, endings as in endings.py).
A prototype: it wraps ``ScriptedReceiver._hand_goal``, which no config does."""

import sys

import torch
from endings import first_episode_endings

from handover import rotations as rot
from handover import scripted
from handover.sim.config import compose_config
from handover.task import make_env

mix = float(sys.argv[1])
hand_goal = scripted.ScriptedReceiver._hand_goal


def part_turned_hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target):
    # normalised linear blend of the two orientations, the grasp frame's sign matched to the target's
    target = target.clone().double()
    target_q = rot.normalize(target[:, 3:])
    sign = torch.sign((target_q * grasp_q).sum(1, keepdim=True))
    target[:, 3:] = rot.normalize(mix * target_q + (1.0 - mix) * sign * grasp_q)
    return hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target)


scripted.ScriptedReceiver._hand_goal = part_turned_hand_goal
cfg = compose_config(["sim=cpu", f"object={sys.argv[2]}", "scripted.grasp_shift=0.02", *sys.argv[3:]], "imitate")
cfg.sim.num_envs = 192
env = make_env(cfg)
endings = first_episode_endings(env, scripted.ScriptedPolicy(env, scripted.receiver_from_config(cfg)))
print(sys.argv[1:], dict(sorted(endings.items())))
