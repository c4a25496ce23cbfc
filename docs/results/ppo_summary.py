"""PPO runs side by side from their metrics.mcap: held-out evaluations, sampled rollouts, the critic's fit and what
PPO's updates did. A results directory's ``summary.py`` names its runs and calls ``print_summary``.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from handover.logging import read_metrics

OBJECTS = ("prism", "short_prism", "cylinder", "short_cylinder")
ROLLOUT_COLUMNS = {  # Episode channel key: (column name, scale of the logged value, decimals)
    "success": ("success %", 100, 1),
    "timeout": ("time-out %", 100, 1),
    "drop_after_grasp": ("drop after grasp %", 100, 1),
    "length": ("length s", 1, 2),
}
SLIPPED_COLUMN = {"slipped_success": ("slipped success %", 100, 1)}
"""Logged since the thirty-second session (the training's indeterminations): a column when every run has it."""
UPDATE_COLUMNS = ("surrogate_gain", "clipped_surrogate_gain", "clip_fraction", "approx_kl")


@dataclass(frozen=True)
class Run:
    """One run dir and the iterations [lo, hi) to average over: the critic-only warm-up (None without one), then the
    spans in which the actor learns, the first and the last of which the rollout table compares."""

    label: str
    warmup: tuple[int, int] | None
    spans: tuple[tuple[int, int], ...]


def span_mean(channel: dict, key: str, lo: int, hi: int) -> float:
    """Over the iterations that logged a value: one that ended no episode logs its outcomes as NaN (a resumed run's
    first few, whose worlds all start at a reset)."""
    iteration = np.asarray(channel["iteration"])
    return float(np.nanmean(np.asarray(channel[key])[(iteration >= lo) & (iteration < hi)]))


def span_name(lo: int, hi: int) -> str:
    return f"{lo}-{hi - 1}"


def print_object_header(leading: dict[str, str]) -> None:
    """A table's header: the ``leading`` columns (name: Markdown alignment), then one right-aligned per object."""
    print("| " + " | ".join([*leading, *OBJECTS]) + " |")
    print("|" + "".join(f"{align}|" for align in leading.values()) + "---:|" * len(OBJECTS))


def print_summary(here: Path, runs: dict[str, Run]) -> None:
    metrics = {name: read_metrics(here / name) for name in runs}
    print_evaluations(runs, metrics)
    print_rollouts(runs, metrics)
    print_curriculum(runs, metrics)
    print_critic(runs, metrics)
    print_updates(runs, metrics)


def print_evaluations(runs: dict[str, Run], metrics: dict) -> None:
    print("## Held-out total success, indetermination in brackets (1,024 episodes per object, the actor's mean)\n")
    print_object_header({"run": "---", "iteration": "---:", "env steps": "---:"})
    for name, run in runs.items():
        evals = metrics[name]["Eval"]
        for i, iteration in enumerate(evals["iteration"]):
            cells = " | ".join(
                f"{100 * evals[f'{o}/total_success'][i]:.1f} ({100 * evals[f'{o}/indetermination'][i]:.1f})"
                for o in OBJECTS
            )
            print(f"| {name} ({run.label}) | {iteration} | {evals['env_steps'][i] / 1e6:.1f} M | {cells} |")
    # Logged since the thirtieth session: the handovers' speed against the interpenetration threshold
    with_speed = [name for name in runs if f"{OBJECTS[0]}/success_speed_p90" in metrics[name]["Eval"]]
    if not with_speed:
        return
    print("\n## The successes' 90th-percentile largest speed in the giver palm frame [m/s] (same evaluations)\n")
    print_object_header({"run": "---", "iteration": "---:"})
    for name in with_speed:
        evals = metrics[name]["Eval"]
        for i, iteration in enumerate(evals["iteration"]):
            cells = " | ".join(f"{evals[f'{o}/success_speed_p90'][i]:.3f}" for o in OBJECTS)
            print(f"| {name} ({runs[name].label}) | {iteration} | {cells} |")


def print_groups_at(here: Path, groups: dict[str, dict[str, str]], iterations: tuple[int, ...]) -> None:
    """Each group's runs (group: {run dir: label}) at each of ``iterations``' held-out evaluations, with the group's
    mean and the total success's sample std: recipes compared at the same iterations over their training seeds."""
    evals = {name: read_metrics(here / name)["Eval"] for members in groups.values() for name in members}
    for iteration in iterations:
        print(f"## Held-out evaluation at iteration {iteration}: total success, indetermination in brackets; "
              "each group's mean ± the total's sample std\n")  # fmt: skip
        print_object_header({"group": "---", "run": "---"})
        for group, members in groups.items():
            rates = []  # run, object, (total, indetermination)
            for name, label in members.items():
                run, i = evals[name], list(evals[name]["iteration"]).index(iteration)
                rates.append([(100 * run[f"{o}/total_success"][i], 100 * run[f"{o}/indetermination"][i])
                              for o in OBJECTS])  # fmt: skip
                cells = " | ".join(f"{t:.1f} ({d:.1f})" for t, d in rates[-1])
                print(f"| {group} | {name} ({label}) | {cells} |")
            per_object = np.array(rates)
            mean, std = per_object.mean(axis=0), per_object.std(axis=0, ddof=1)
            cells = [f"{mean[o, 0]:.1f} ({mean[o, 1]:.1f}) ± {std[o, 0]:.1f}" for o in range(len(OBJECTS))]
            print(f"| {group} | mean ± std of the total | " + " | ".join(cells) + " |")
        print()


def print_rollouts(runs: dict[str, Run], metrics: dict) -> None:
    print("\n## Training rollouts (actions sampled), mean over the run's first and last spans\n")
    logged = all(f"{OBJECTS[0]}/episode/slipped_success" in metrics[name]["Episode"] for name in runs)
    columns = {**ROLLOUT_COLUMNS, **SLIPPED_COLUMN} if logged else ROLLOUT_COLUMNS
    header = [f"{column} {which}" for column, _, _ in columns.values() for which in ("first", "last")]
    print("| run | spans | object | " + " | ".join(header) + " |")
    print("|---|---|---|" + "---:|" * len(header))
    for name, run in runs.items():
        episodes, compared = metrics[name]["Episode"], (run.spans[0], run.spans[-1])
        spans = " / ".join(span_name(*span) for span in compared)
        for o in OBJECTS:
            cells = [
                f"{scale * span_mean(episodes, f'{o}/episode/{key}', *span):.{decimals}f}"
                for key, (_, scale, decimals) in columns.items()
                for span in compared
            ]
            print(f"| {name} ({run.label}) | {spans} | {o} | " + " | ".join(cells) + " |")


def print_curriculum(runs: dict[str, Run], metrics: dict) -> None:
    """``curriculum=failure_weighted``'s estimates: the bank's mean failure rate and the draw's (the rate a reset
    meets), which a floor of 0 would push to the hardest entries and the uniform draw keeps equal."""
    weighted = [name for name in runs if "curriculum/failure_rate" in metrics[name]["Episode"]]
    if not weighted:
        return
    print("\n## failure_weighted: the bank's mean failure rate / the draw's, % (mean over the first and last spans)\n")
    print_object_header({"run": "---", "spans": "---"})
    for name in weighted:
        run, episodes = runs[name], metrics[name]["Episode"]
        for span in (run.spans[0], run.spans[-1]):
            cells = " | ".join(
                " / ".join(f"{100 * span_mean(episodes, f'{o}/curriculum/{key}', *span):.1f}"
                           for key in ("failure_rate", "drawn_failure_rate"))
                for o in OBJECTS
            )  # fmt: skip
            print(f"| {name} ({run.label}) | {span_name(*span)} | {cells} |")


def print_critic(runs: dict[str, Run], metrics: dict) -> None:
    print("\n## The critic: the rollout's return targets against the values it gave them (mean over iterations)\n")
    print("| run | iterations | explained variance | mean error | return std | Loss/value |")
    print("|---|---|---:|---:|---:|---:|")
    for name, run in runs.items():
        m = metrics[name]
        for lo, hi in (run.warmup, *run.spans) if run.warmup else run.spans:
            cells = " | ".join(
                f"{span_mean(m['Value'], key, lo, hi):.3g}"
                for key in ("explained_variance", "mean_error", "return_std")
            )
            value_loss = span_mean(m["Loss"], "value", lo, hi)
            print(f"| {name} ({run.label}) | {span_name(lo, hi)} | {cells} | {value_loss:.4g} |")


def print_updates(runs: dict[str, Run], metrics: dict) -> None:
    print("\n## PPO's actor updates (median over the iterations named)\n")
    print("| run | iterations | " + " | ".join(UPDATE_COLUMNS) + " | policy std at the span's end |")
    print("|---|---|" + "---:|" * len(UPDATE_COLUMNS) + "---|")
    for name, run in runs.items():
        update, model = metrics[name]["Update"], metrics[name]["Model"]
        iteration = np.asarray(update["iteration"])
        for lo, hi in run.spans:
            chosen = (iteration >= lo) & (iteration < hi)
            cells = " | ".join(f"{np.median(np.asarray(update[key])[chosen]):.2e}" for key in UPDATE_COLUMNS)
            std = np.asarray(model["mean_policy_std"])[np.asarray(model["iteration"]) == hi - 1][0]
            print(f"| {name} ({run.label}) | {span_name(lo, hi)} | {cells} | {std:.4f} |")
