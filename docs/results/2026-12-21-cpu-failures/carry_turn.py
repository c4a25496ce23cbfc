"""The scripted receiver carrying to the target's orientation turned about a receiver-base axis:
``python carry_turn.py AXIS DEGREES OBJECT [overrides]`` (96 worlds, each world's first episode).
A prototype: it wraps ``ScriptedReceiver._hand_goal``, which no config does."""

import sys

import torch
from scipy.spatial.transform import Rotation

from handover import rotations as rot
from handover import scripted
from handover.sim.config import compose_config
from handover.task import make_env

turn = torch.tensor(Rotation.from_euler(sys.argv[1], float(sys.argv[2]), degrees=True).as_quat()).unsqueeze(0)
hand_goal = scripted.ScriptedReceiver._hand_goal


def turned_hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target):
    target = target.clone().double()
    target[:, 3:] = rot.quat_mul(turn.to(target), rot.normalize(target[:, 3:]))
    return hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target)


scripted.ScriptedReceiver._hand_goal = turned_hand_goal
cfg = compose_config(["sim=cpu", f"object={sys.argv[3]}", "scripted.grasp_shift=0.02", *sys.argv[4:]], "imitate")
cfg.sim.num_envs = 96
rates = scripted.run_scripted(make_env(cfg), scripted.receiver_from_config(cfg))
print(*sys.argv[1:4], {k: round(100 * v, 1) for k, v in rates.items()})
