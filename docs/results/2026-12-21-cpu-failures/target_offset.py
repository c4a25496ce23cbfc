"""The scripted receiver with the target (its start hand frame) moved, and how each world's first episode ended:
``python target_offset.py DX DY DZ OBJECT [overrides]`` (offset [m] in the receiver base frame, 192 worlds).
A prototype: it moves the env's target tensor in place, which no config does."""

import sys

import torch
from prototype import expert_env, first_episode_endings

from handover.scripted import ScriptedPolicy

_, env, receiver = expert_env(sys.argv[4], sys.argv[5:], worlds=192)
env.task_views()["target"][:, :3] += torch.tensor([float(v) for v in sys.argv[1:4]])
endings = first_episode_endings(env, ScriptedPolicy(env, receiver))
print(sys.argv[1:], dict(sorted(endings.items())))
