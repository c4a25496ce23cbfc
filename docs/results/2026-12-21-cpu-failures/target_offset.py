"""The scripted receiver with the target (its start hand frame) moved, and how each world's first episode ended:
``python target_offset.py DX DY DZ OBJECT [overrides]`` (offset [m] in the receiver base frame, 192 worlds).
A prototype: it moves the env's target tensor in place, which no config does."""

import sys

import torch
from endings import first_episode_endings

from handover import scripted
from handover.sim.config import compose_config
from handover.task import make_env

cfg = compose_config(["sim=cpu", f"object={sys.argv[4]}", "scripted.grasp_shift=0.02", *sys.argv[5:]], "imitate")
cfg.sim.num_envs = 192
env = make_env(cfg)
env.task_views()["target"][:, :3] += torch.tensor([float(v) for v in sys.argv[1:4]])
endings = first_episode_endings(env, scripted.ScriptedPolicy(env, scripted.receiver_from_config(cfg)))
print(sys.argv[1:], dict(sorted(endings.items())))
