"""Does the direction the receiver carries in, seen from the giver's palm, decide the cylinder's drops?
``python carry_direction.py OBJECT [OVERRIDES...]`` (the scripted receiver of the four-object imitation, each
world's first episode of 192, the draws of ``2026-12-21-cpu-inset/scripted_endings.py``). Per ending, the unit
vector from the grasp frame to the target at reset in the giver palm frame (the carry's direction; the object
is fixed in that frame at reset), mean and spread per axis; then drops and successes by quartile of each axis."""

import collections
import itertools
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, first_episode_labels

from handover import rotations as rot
from handover.scripted import ScriptedPolicy

cfg, env, receiver = expert_env(sys.argv[1], sys.argv[2:], worlds=192)
labels = np.array(first_episode_labels(env, ScriptedPolicy(env, receiver)))
views = env.task_views()
env.restart()  # back into those first episodes
giver = views["giver"].double().clone()
carry = views["target"][:, :3].double() - views["grasp"][:, :3].double()
in_palm = rot.quat_apply(rot.quat_conj(giver[:, 3:]), carry)
in_palm = (in_palm / torch.linalg.vector_norm(in_palm, dim=1, keepdim=True)).numpy()
print(sys.argv[1:], dict(sorted(collections.Counter(labels).items())))
print("object centre in the giver palm frame:", list(cfg.object.pos_in_giver_palm))
for ending in ("success", "drop after grasp", "timeout at target, giver touching", "timeout short of target"):
    m = labels == ending
    if m.any():
        mean, std = in_palm[m].mean(0), in_palm[m].std(0)
        print(f"{ending:36s} n={m.sum():3d}  carry in palm frame x {mean[0]:+.2f}±{std[0]:.2f}"
              f"  y {mean[1]:+.2f}±{std[1]:.2f}  z {mean[2]:+.2f}±{std[2]:.2f}")
for axis, name in enumerate("xyz"):
    edges = np.quantile(in_palm[:, axis], [0, 0.25, 0.5, 0.75, 1])
    shares = []
    for lo, hi in itertools.pairwise(edges):
        m = (in_palm[:, axis] >= lo) & (in_palm[:, axis] <= hi)
        shares.append(f"[{lo:+.2f},{hi:+.2f}]: drops {np.sum(labels[m] == 'drop after grasp')}/{m.sum()}, "
                      f"successes {np.sum(labels[m] == 'success')}")
    print(f"by palm {name} quartile: " + "; ".join(shares))
