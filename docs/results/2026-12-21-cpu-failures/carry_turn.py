"""The scripted receiver carrying to the target's orientation turned about a receiver-base axis:
``python carry_turn.py AXIS DEGREES OBJECT [overrides]`` (96 worlds, each world's first episode)."""

import sys

import torch
from prototype import carry_to, expert_env
from scipy.spatial.transform import Rotation

from handover import rotations as rot
from handover.scripted import run_scripted

turn = torch.tensor(Rotation.from_euler(sys.argv[1], float(sys.argv[2]), degrees=True).as_quat()).unsqueeze(0)


def turned(target, grasp_q):
    target[:, 3:] = rot.quat_mul(turn.to(target), rot.normalize(target[:, 3:]))
    return target


carry_to(turned)
_, env, receiver = expert_env(sys.argv[3], sys.argv[4:], worlds=96)
rates = run_scripted(env, receiver)
print(*sys.argv[1:4], {k: round(100 * v, 1) for k, v in rates.items()})
