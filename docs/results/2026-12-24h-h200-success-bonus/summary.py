"""The two runs side by side: held-out evaluations, sampled rollouts, the critic's fit and what PPO's updates did.

``cd docs/results/2026-12-24h-h200-success-bonus && python summary.py > summary.md``
"""

from pathlib import Path

import numpy as np

from handover.logging import read_metrics

HERE = Path(__file__).parent
OBJECTS = ("prism", "short_prism", "cylinder", "short_cylinder")
RUNS = {"ppo_a": "bonus 300", "ppo_b": "bonus 3,000"}
WARMUP = 20  # critic_warmup_iterations: iterations 0-19 train the critic only
SPANS = ((WARMUP, 60), (100, 140), (200, 239))
ROLLOUT_COLUMNS = {  # Episode channel key: (column name, scale of the logged value, decimals)
    "success": ("success %", 100, 1),
    "timeout": ("time-out %", 100, 1),
    "drop_after_grasp": ("drop after grasp %", 100, 1),
    "length": ("length s", 1, 2),
}
ROLLOUT_SPANS = (SPANS[0], SPANS[-1])
UPDATE_COLUMNS = ("surrogate_gain", "clipped_surrogate_gain", "clip_fraction", "approx_kl")


def span_mean(channel: dict, key: str, lo: int, hi: int) -> float:
    iteration = np.asarray(channel["iteration"])
    return float(np.asarray(channel[key])[(iteration >= lo) & (iteration < hi)].mean())


def span_name(lo: int, hi: int) -> str:
    return f"{lo}-{hi - 1}"


metrics = {run: read_metrics(HERE / run) for run in RUNS}

print("## Held-out total success, indetermination in brackets (1,024 episodes per object, the actor's mean)\n")
print("| run | iteration | env steps | " + " | ".join(OBJECTS) + " |")
print("|---|---:|---:|" + "---:|" * len(OBJECTS))
for run, label in RUNS.items():
    evals = metrics[run]["Eval"]
    for i, iteration in enumerate(evals["iteration"]):
        cells = " | ".join(
            f"{100 * evals[f'{o}/total_success'][i]:.1f} ({100 * evals[f'{o}/indetermination'][i]:.1f})"
            for o in OBJECTS
        )
        print(f"| {run} ({label}) | {iteration} | {evals['env_steps'][i] / 1e6:.1f} M | {cells} |")

print("\n## Training rollouts (actions sampled), mean over the iterations named\n")
header = [f"{name} {span_name(*span)}" for name, _, _ in ROLLOUT_COLUMNS.values() for span in ROLLOUT_SPANS]
print("| run | object | " + " | ".join(header) + " |")
print("|---|---|" + "---:|" * len(header))
for run, label in RUNS.items():
    episodes = metrics[run]["Episode"]
    for o in OBJECTS:
        cells = [
            f"{scale * span_mean(episodes, f'{o}/episode/{key}', *span):.{decimals}f}"
            for key, (_, scale, decimals) in ROLLOUT_COLUMNS.items()
            for span in ROLLOUT_SPANS
        ]
        print(f"| {run} ({label}) | {o} | " + " | ".join(cells) + " |")

print("\n## The critic: the rollout's return targets against the values it gave them (mean over iterations)\n")
print("| run | iterations | explained variance | mean error | return std | Loss/value |")
print("|---|---|---:|---:|---:|---:|")
for run, label in RUNS.items():
    m = metrics[run]
    for lo, hi in ((0, WARMUP), *SPANS):
        cells = " | ".join(
            f"{span_mean(m['Value'], key, lo, hi):.3g}" for key in ("explained_variance", "mean_error", "return_std")
        )
        print(f"| {run} ({label}) | {span_name(lo, hi)} | {cells} | {span_mean(m['Loss'], 'value', lo, hi):.4g} |")

print("\n## PPO's actor updates (median over the iterations named)\n")
print("| run | iterations | " + " | ".join(UPDATE_COLUMNS) + " | policy std at the span's end |")
print("|---|---|" + "---:|" * len(UPDATE_COLUMNS) + "---|")
for run, label in RUNS.items():
    update, model = metrics[run]["Update"], metrics[run]["Model"]
    iteration = np.asarray(update["iteration"])
    for lo, hi in SPANS:
        chosen = (iteration >= lo) & (iteration < hi)
        cells = " | ".join(f"{np.median(np.asarray(update[key])[chosen]):.2e}" for key in UPDATE_COLUMNS)
        std = np.asarray(model["mean_policy_std"])[np.asarray(model["iteration"]) == hi - 1][0]
        print(f"| {run} ({label}) | {span_name(lo, hi)} | {cells} | {std:.4f} |")
