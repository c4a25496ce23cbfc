"""The two runs side by side: held-out evaluations, sampled rollouts, and PPO's own numbers.

``python docs/results/2026-12-24c-h200-action-std/summary.py > docs/results/2026-12-24c-h200-action-std/summary.md``
"""

from pathlib import Path

import numpy as np

from handover.logging import read_metrics

HERE = Path(__file__).parent
OBJECTS = ("prism", "short_prism", "cylinder", "short_cylinder")
RUNS = {"ppo_a": "std 0.02", "ppo_b": "std 0.05"}
# Iterations 0-9 train the critic only (critic_warmup_iterations=10) and few episodes end in them.
SPANS = ((10, 30), (30, 60), (60, 80))


def span_mean(channel: dict, key: str, lo: int, hi: int) -> float:
    iteration = np.asarray(channel["iteration"])
    return float(np.asarray(channel[key])[(iteration >= lo) & (iteration < hi)].mean())


print("## Held-out total success (1,024 episodes per object, seed 1000, the actor's mean)\n")
print("| run | iteration | env steps | " + " | ".join(OBJECTS) + " |")
print("|---|---:|---:|" + "---:|" * len(OBJECTS))
metrics = {run: read_metrics(HERE / run) for run in RUNS}
for run, label in RUNS.items():
    evals = metrics[run]["Eval"]
    for i, iteration in enumerate(evals["iteration"]):
        cells = " | ".join(f"{100 * evals[f'{o}/total_success'][i]:.1f}" for o in OBJECTS)
        print(f"| {run} ({label}) | {iteration} | {evals['env_steps'][i] / 1e6:.1f} M | {cells} |")

print("\n## Training rollouts (actions sampled): success and drops after the grasp, mean over iterations\n")
print("| run | object | " + " | ".join(f"success {lo}-{hi - 1}" for lo, hi in SPANS) + " | drops 60-79 |")
print("|---|---|" + "---:|" * (len(SPANS) + 1))
for run, label in RUNS.items():
    episodes = metrics[run]["Episode"]
    for o in OBJECTS:
        cells = " | ".join(f"{100 * span_mean(episodes, f'{o}/episode/success', lo, hi):.1f}" for lo, hi in SPANS)
        drops = 100 * span_mean(episodes, f"{o}/episode/drop_after_grasp", 60, 80)
        print(f"| {run} ({label}) | {o} | {cells} | {drops:.1f} |")

print("\n## PPO after the critic's warm-up (iterations 10-79)\n")
print("| run | surrogate > 0 | surrogate median | learning rate median (at the 1e-5 floor) | std first → last |")
print("|---|---:|---:|---:|---|")
for run, label in RUNS.items():
    m = metrics[run]
    surrogate = np.asarray(m["Loss"]["surrogate"])[10:]
    rate = np.asarray(m["Optimizer"]["learning_rate"])[10:]
    std = np.asarray(m["Model"]["mean_policy_std"])
    print(
        f"| {run} ({label}) | {100 * (surrogate > 0).mean():.0f} % | {np.median(surrogate):.5f} | "
        f"{np.median(rate):.1e} ({100 * (rate <= 1.01e-5).mean():.0f} %) | {std[0]:.4f} → {std[-1]:.4f} |"
    )
