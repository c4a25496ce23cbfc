"""The scripted receiver carrying to a point beside the target (the target itself unchanged):
``python carry_offset.py DX DY DZ OBJECT [overrides]`` (offset [m] in the receiver base frame, 96 worlds).
A prototype: it wraps ``ScriptedReceiver._hand_goal``, which no config does."""

import sys

import torch

from handover import scripted
from handover.sim.config import compose_config
from handover.task import make_env

offset = torch.tensor([float(v) for v in sys.argv[1:4]], dtype=torch.float64)
hand_goal = scripted.ScriptedReceiver._hand_goal


def shifted_hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target):
    target = target.clone().double()
    target[:, :3] += offset.to(target)
    return hand_goal(self, phase, depth, hand_p, aim_p, grasp_p, grasp_q, target)


scripted.ScriptedReceiver._hand_goal = shifted_hand_goal
cfg = compose_config(["sim=cpu", f"object={sys.argv[4]}", "scripted.grasp_shift=0.02", *sys.argv[5:]], "imitate")
cfg.sim.num_envs = 96
rates = scripted.run_scripted(make_env(cfg), scripted.receiver_from_config(cfg))
print(sys.argv[1:5], {k: round(100 * v, 1) for k, v in rates.items()})
