"""The scripted receiver carrying to a point beside the target (the target itself unchanged):
``python carry_offset.py DX DY DZ OBJECT [overrides]`` (offset [m] in the receiver base frame, 96 worlds)."""

import sys

import torch
from prototype import carry_to, expert_env

from handover.scripted import run_scripted

offset = torch.tensor([float(v) for v in sys.argv[1:4]], dtype=torch.float64)


def shifted(target, grasp_q):
    target[:, :3] += offset.to(target)
    return target


carry_to(shifted)
_, env, receiver = expert_env(sys.argv[4], sys.argv[5:], worlds=96)
rates = run_scripted(env, receiver)
print(sys.argv[1:5], {k: round(100 * v, 1) for k, v in rates.items()})
