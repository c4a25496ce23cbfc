"""The two runs side by side, beside the twenty-seventh session's run A (std 0.02 with a success counted as a
time-out and the clipped value loss): held-out evaluations, sampled rollouts, the critic's fit and what PPO's
updates did.

``python docs/results/2026-12-24e-sct-off/summary.py > docs/results/2026-12-24e-sct-off/summary.md``
"""

from pathlib import Path

import numpy as np

from handover.logging import read_metrics

HERE = Path(__file__).parent
OBJECTS = ("prism", "short_prism", "cylinder", "short_cylinder")
RUNS = {
    HERE / "ppo_a": "success ends the episode, unclipped value loss",
    HERE / "ppo_b": "the same, learning rate 1e-5 from the start",
    HERE.parent / "2026-12-24c-h200-action-std" / "ppo_a": "before: success as a time-out, clipped (24c ppo_a)",
}
# Iterations 0-9 train the critic only (critic_warmup_iterations=10) and few episodes end in them.
SPANS = ((10, 30), (30, 60), (60, 80))


def span_mean(channel: dict, key: str, lo: int, hi: int) -> float:
    iteration = np.asarray(channel["iteration"])
    return float(np.asarray(channel[key])[(iteration >= lo) & (iteration < hi)].mean())


def name(run: Path) -> str:
    return f"{run.parent.name[:14]}/{run.name}"


metrics = {run: read_metrics(run) for run in RUNS}

print("## Held-out total success (1,024 episodes per object, seed 1000, the actor's mean)\n")
print("| run | iteration | env steps | " + " | ".join(OBJECTS) + " |")
print("|---|---:|---:|" + "---:|" * len(OBJECTS))
for run, label in RUNS.items():
    evals = metrics[run]["Eval"]
    for i, iteration in enumerate(evals["iteration"]):
        cells = " | ".join(f"{100 * evals[f'{o}/total_success'][i]:.1f}" for o in OBJECTS)
        print(f"| {name(run)} ({label}) | {iteration} | {evals['env_steps'][i] / 1e6:.1f} M | {cells} |")

print("\n## Training rollouts (actions sampled): success, mean over iterations\n")
print("| run | object | " + " | ".join(f"success {lo}-{hi - 1}" for lo, hi in SPANS) + " |")
print("|---|---|" + "---:|" * len(SPANS))
for run in RUNS:
    episodes = metrics[run]["Episode"]
    last = int(np.max(episodes["iteration"]))
    for o in OBJECTS:
        key = f"{o}/episode/success"
        cells = " | ".join(f"{100 * span_mean(episodes, key, lo, hi):.1f}" if lo <= last else "-" for lo, hi in SPANS)
        print(f"| {name(run)} | {o} | {cells} |")

print("\n## The critic: the rollout's return targets against the values it gave them (mean over iterations)\n")
print("| run | iterations | explained variance | mean error | return std | Loss/value |")
print("|---|---|---:|---:|---:|---:|")
for run in RUNS:
    m = metrics[run]
    if "Value" not in m:
        print(f"| {name(run)} | - | not logged (before the Value channel) | | | |")
        continue
    for lo, hi in ((0, 10), *SPANS):
        if lo > int(np.max(m["Value"]["iteration"])):
            continue
        cells = " | ".join(
            f"{span_mean(m['Value'], key, lo, hi):.3g}" for key in ("explained_variance", "mean_error", "return_std")
        )
        print(f"| {name(run)} | {lo}-{hi - 1} | {cells} | {span_mean(m['Loss'], 'value', lo, hi):.4g} |")

print("\n## PPO after the critic's warm-up (iterations 10 on)\n")
print(
    "| run | Loss/surrogate > 0 | its median | surrogate gain > 0 | its median | clipped gain median | clip fraction "
    "median | approx KL median | learning rate median | std first → last |"
)
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
for run in RUNS:
    m = metrics[run]
    surrogate = np.asarray(m["Loss"]["surrogate"])[10:]
    rate = np.asarray(m["Optimizer"]["learning_rate"])[10:]
    std = np.asarray(m["Model"]["mean_policy_std"])
    if "Update" in m:
        update = {key: np.asarray(values)[10:] for key, values in m["Update"].items()}
        gain, clipped_gain = update["surrogate_gain"], update["clipped_surrogate_gain"]
        cells = (
            f"{100 * (gain > 0).mean():.0f} % | {np.median(gain):.2e} | {np.median(clipped_gain):.2e} | "
            f"{np.median(update['clip_fraction']):.3f} | {np.median(update['approx_kl']):.2e}"
        )
    else:
        cells = "not logged | | | |"
    print(
        f"| {name(run)} | {100 * (surrogate > 0).mean():.0f} % | {np.median(surrogate):.5f} | {cells} | "
        f"{np.median(rate):.1e} | {std[0]:.4f} → {std[-1]:.4f} |"
    )
