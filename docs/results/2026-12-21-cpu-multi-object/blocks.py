"""Rollout statistics of a multi-object run in blocks of iterations, per object:
``python docs/results/2026-12-21-cpu-multi-object/blocks.py RUN_DIR`` (reads its metrics.mcap)."""

import sys

import numpy as np

from handover.logging import read_metrics

OBJECTS = ("prism", "short_prism", "cylinder", "short_cylinder")
BLOCKS = ((0, 10), (10, 30), (30, 60), (60, 90), (90, 120), (120, 150), (150, 180))
KEYS = ("success", "drop_after_grasp", "timeout")

episode = read_metrics(sys.argv[1])["Episode"]
iteration = np.asarray(episode["iteration"])
print("| object | ending | " + " | ".join(f"it. {a}-{b - 1}" for a, b in BLOCKS) + " |")
print("|---|---|" + "---:|" * len(BLOCKS))
for name in OBJECTS:
    for key in KEYS:
        values = np.asarray(episode[f"{name}/episode/{key}"])
        means = [np.nanmean(values[(iteration >= a) & (iteration < b)]) for a, b in BLOCKS]
        print(f"| {name} | {key} | " + " | ".join(f"{m:.2f}" for m in means) + " |")
