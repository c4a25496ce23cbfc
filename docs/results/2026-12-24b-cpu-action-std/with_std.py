"""Write a copy of a checkpoint whose actor samples with another action std (every dimension; scalar std).

    python docs/results/2026-12-24b-cpu-action-std/with_std.py CHECKPOINT STD OUT
"""

import sys

import torch

source, std, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
checkpoint = torch.load(source, weights_only=True)
checkpoint["actor_state_dict"]["distribution.std_param"].fill_(std)
torch.save(checkpoint, out)
