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
FIRST_ACTOR_UPDATE = 10  # critic_warmup_iterations=10: iterations 0-9 train the critic only

print("| run | iterations | " + " | ".join(UPDATE) + " | Loss/surrogate | learning rate | explained variance |")
print("|---|---|" + "---:|" * (len(UPDATE) + 3))
for run, label in RUNS.items():
    m = read_metrics(HERE / run)
    for name, span in (("10 (first actor update)", slice(10, 11)), ("11-25 (median)", slice(11, None))):
        cells = [np.median(np.asarray(m["Update"][key])[span]) for key in UPDATE]
        cells += [np.median(np.asarray(m["Loss"]["surrogate"])[span])]
        cells += [np.median(np.asarray(m["Optimizer"]["learning_rate"])[span])]
        cells += [np.median(np.asarray(m["Value"]["explained_variance"])[span])]
        print(f"| {run} ({label}) | {name} | " + " | ".join(f"{c:.3g}" for c in cells) + " |")
    warmup = np.asarray(m["Value"]["explained_variance"])[:FIRST_ACTOR_UPDATE]
    print(f"| {run} | 0-9 (critic only) | | | | | | | explained variance {warmup[0]:.3f} → {warmup[-1]:.3f} |")
