"""Where the giver's palm starts against the target, by how the scripted receiver's first episode ended:
``python giver_reach.py OBJECT`` (192 worlds). Distances in the receiver base frame, at the reset (the giver
holds still after it with the static giver)."""

import collections
import itertools
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "2026-12-21-cpu-failures"))
from prototype import expert_env, first_episode_labels

from handover.scripted import ScriptedPolicy

_, env, receiver = expert_env(sys.argv[1], [], worlds=192)
views, starts = env.task_views(), []
reset = env.reset


def reset_and_keep_the_start():
    obs = reset()
    starts.append((views["giver"][:, :3] - views["target"][:, :3]).clone())
    return obs


env.reset = reset_and_keep_the_start  # first_episode_labels resets once: the first episodes' giver poses
labels = first_episode_labels(env, ScriptedPolicy(env, receiver))
(palm_to_target,) = starts
by_label = collections.defaultdict(list)
for w, label in enumerate(labels):
    by_label[label].append(w)
print(f"{sys.argv[1]}: giver palm - target [m], median (10th-90th percentile), by ending of 192 first episodes")
for label, worlds in sorted(by_label.items()):
    offsets = palm_to_target[worlds]
    q = torch.tensor([0.1, 0.5, 0.9], dtype=offsets.dtype)
    parts = [f"{axis} {v[1]:+.3f} ({v[0]:+.3f}..{v[2]:+.3f})"
             for axis, v in zip(("x", "y", "z"), torch.quantile(offsets, q, dim=0).T.tolist(), strict=True)]
    distance = torch.quantile(offsets.norm(dim=1), q).tolist()
    print(f"  {label:34s} n={len(worlds):3d}  |d| {distance[1]:.3f} ({distance[0]:.3f}..{distance[2]:.3f})  "
          + "  ".join(parts))
print("  by |giver palm - target| [m]: episodes, successes, time-outs at the target with the giver touching")
distance = palm_to_target.norm(dim=1)
edges = [0.0, 0.25, 0.30, 0.35, 0.40, 1.0]
for low, high in itertools.pairwise(edges):
    worlds = [w for w in range(len(labels)) if low <= distance[w] < high]
    count = collections.Counter(labels[w] for w in worlds)
    print(f"  {low:.2f}-{high:.2f}: {len(worlds):3d} episodes, {count['success']:3d} successes, "
          f"{count['timeout at target, giver touching']:3d} held at the target with the giver touching")
