"""Does the receiver carry what it grasped? ``python carry.py EVAL_DIR/eval.mcap``: per ending of the grasped
episodes, the grasp frame's translational distance to the target (d_TGT) at the grasp, at the episode's end, and
the least after the grasp (medians over the episodes)."""

import sys
from collections import defaultdict

import numpy as np

from handover.kernels import episode as ek
from handover.logging import read_tables
from handover.report import episode_distances


def ending(bits: int, outcome: str) -> str:
    for name in ("DROP", "OBJECT_LOST", "TIMEOUT"):
        if bits & getattr(ek, f"OUTCOME_{name}"):
            return name.lower()
    return outcome  # success or indetermination


path = sys.argv[1]
episodes = read_tables(path)["episodes"]
columns = (episodes[name] for name in ("world", "episode", "outcome_bits", "outcome"))
ending_of = {(w, k): ending(bits, outcome) for w, k, bits, outcome in zip(*columns, strict=True)}
rows = defaultdict(list)
for key, series in episode_distances(path, frame="target", outcomes=None).items():
    grasped = np.flatnonzero(series[:, 3] > 0)  # columns: total, translation, rotation, grasped
    if grasped.size:
        g = grasped[0]
        rows[ending_of[key]].append((len(series) - g, series[g, 1], series[-1, 1], series[g:, 1].min()))
print("| ending | grasped episodes | post-grasp steps | d_TGT translation at the grasp | at the end "
      "| least after the grasp |")
print("|---|---:|---:|---:|---:|---:|")
for name, values in sorted(rows.items()):
    steps, at_grasp, at_end, least = np.median(np.array(values), axis=0)
    print(f"| {name} | {len(values)} | {steps:.0f} | {at_grasp:.2f} m | {at_end:.2f} m | {least:.2f} m |")
