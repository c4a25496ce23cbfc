"""Where the giver is in the episodes that end at the target with its opened hand still on the object:
``python giver_poses.py OBJECT [OVERRIDES...]`` (the scripted receiver of the four-object imitation, each world's
first episode of 192). Per ending, the giver palm's reset position in the receiver base frame, its distance to
the target and its rotation from the successes' mean orientation, mean and range."""

import collections
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, first_episode_labels

from handover.scripted import ScriptedPolicy

_, env, receiver = expert_env(sys.argv[1], sys.argv[2:], worlds=192)
labels = np.array(first_episode_labels(env, ScriptedPolicy(env, receiver)))  # the draws of scripted_endings.py
views = env.task_views()
env.restart()  # back into those first episodes
giver = views["giver"][:, :3].numpy().copy()  # their giver palm at reset, receiver base frame
target = views["target"][:, :3].numpy().copy()
quat = views["giver"][:, 3:].numpy().astype(np.float64)  # xyzw
print(sys.argv[1:], dict(sorted(collections.Counter(labels).items())))
distance = np.linalg.norm(giver - target, axis=1)
reference = quat[labels == "success"]
reference = reference * np.sign(reference @ reference[0])[:, None]  # one hemisphere: q and -q are one rotation
reference = reference.mean(axis=0) / np.linalg.norm(reference.mean(axis=0))
rotation = 2 * np.arccos(np.clip(np.abs(quat @ reference), 0, 1))


def spread(v, fmt):  # mean (min..max)
    return f"{v.mean():{fmt}} ({v.min():{fmt}}..{v.max():{fmt}})"


for ending in ("success", "timeout at target, giver touching", "drop after grasp", "timeout short of target"):
    m = labels == ending
    if not m.any():
        continue
    p, d, r = giver[m], distance[m], rotation[m]
    print(f"{ending:36s} n={m.sum():3d}  giver palm x {spread(p[:, 0], '+.3f')}  y {p[:, 1].mean():+.3f}"
          f"  z {spread(p[:, 2], '+.3f')}  to target {spread(d, '.3f')} m  rotated {spread(r, '.2f')} rad")
