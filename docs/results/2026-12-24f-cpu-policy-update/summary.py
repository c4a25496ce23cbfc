"""What PPO's updates did to the actor in four 26-iteration CPU runs from the four-object imitation (``Update``
and ``Value`` channels, docs/training.md "Outputs").

``python docs/results/2026-12-24f-cpu-policy-update/summary.py > docs/results/2026-12-24f-cpu-policy-update/summary.md``
"""

from pathlib import Path

import numpy as np

from handover.logging import read_metrics

HERE = Path(__file__).parent
RUNS = {
    "std0.02": "std 0.02, success as a time-out, clipped value loss",
    "std0.05": "std 0.05, success as a time-out, clipped value loss",
    "uncl": "std 0.02, success ends the episode, unclipped value loss",
    "uncl_lr1e5": "as uncl, learning rate 1e-5 from the start",
}
UPDATE = ("surrogate_gain", "clipped_surrogate_gain", "clip_fraction", "approx_kl")
COLUMNS = (  # (channel, key) of each column after the run and its iterations
    *(("Update", key) for key in UPDATE),
    ("Loss", "surrogate"),
    ("Optimizer", "learning_rate"),
    ("Value", "explained_variance"),
)
FIRST_ACTOR_UPDATE = 10  # critic_warmup_iterations=10: iterations 0-9 train the critic only
SPANS = (
    ("10 (first actor update)", slice(FIRST_ACTOR_UPDATE, FIRST_ACTOR_UPDATE + 1)),
    ("11-25 (median)", slice(FIRST_ACTOR_UPDATE + 1, None)),
)

print("| run | iterations | " + " | ".join(UPDATE) + " | Loss/surrogate | learning rate | explained variance |")
print("|---|---|" + "---:|" * len(COLUMNS))
for run, label in RUNS.items():
    m = read_metrics(HERE / run)
    for name, span in SPANS:
        cells = [np.median(np.asarray(m[channel][key])[span]) for channel, key in COLUMNS]
        print(f"| {run} ({label}) | {name} | " + " | ".join(f"{c:.3g}" for c in cells) + " |")
    warmup = np.asarray(m["Value"]["explained_variance"])[:FIRST_ACTOR_UPDATE]
    print(f"| {run} | 0-9 (critic only) | | | | | | | explained variance {warmup[0]:.3f} → {warmup[-1]:.3f} |")
