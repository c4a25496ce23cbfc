"""When the giver slips happen: the carry after the grasp against the giver hand's contact, from an evaluation's
per-step ``distances`` channel (``eval.mcap``, too large to keep here; re-run the evaluation of README.md into a
scratch dir). For the clean successes and the indeterminations apart, at each step after the grasp, the mean speed
at which the grasp frame closes on the target (its translation distance's fall over the next ``WINDOW`` steps, the
slip rule's 0.1 s) and the share of episodes whose giver hand still touches the object.

``python slip_timing.py OBJECT=EVAL_DIR ... > slip_timing.md``
"""

import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from handover.kernels.episode import window_steps
from handover.logging import read_tables

CONTROL_DT = 3 / 275  # [s] docs/task.md: three physics steps of 1/275 s
WINDOW = window_steps(0.1, CONTROL_DT)  # [steps] task.slip_window, rounded as the env's slip rule rounds it
OFFSETS = range(0, 70, 5)  # [steps] after the grasp
OUTCOMES = ("success", "indetermination")


def per_step_series(distances: dict, columns=("giver_object_force", "target_translation")) -> dict[tuple, np.ndarray]:
    """``{(world, episode): (steps, len(columns))}`` in step order, by default the giver-object force [N] and the
    target translation [m]."""
    series = defaultdict(list)
    keys = ("world", "episode", "t", *columns)
    for row in zip(*(distances[c] for c in keys), strict=True):
        for world, episode, t, *values in zip(*row, strict=True):
            series[world, episode].append((t, *values))
    return {key: np.array(sorted(rows))[:, 1:] for key, rows in series.items()}


def profiles(eval_mcap: Path) -> dict[str, dict]:
    """Per outcome: the mean closing speed [m/s] and the share touching at each of OFFSETS, the episode count, and
    the median grasp step, steps from the grasp to the giver hand's last contact, and episode length."""
    tables = read_tables(eval_mcap)
    episodes, series = tables["episodes"], per_step_series(tables["distances"])
    speeds, touching, grasps, contacts, lengths = (defaultdict(list) for _ in range(5))
    columns = ("world", "episode", "outcome", "grasp_step", "length")
    for world, episode, outcome, grasp_step, length in zip(*(episodes[c] for c in columns), strict=True):
        if outcome not in OUTCOMES:
            continue
        force, translation = series[world, episode].T
        steps = [grasp_step + offset for offset in OFFSETS]
        speeds[outcome].append([(translation[i] - translation[i + WINDOW]) / (WINDOW * CONTROL_DT)
                                if i + WINDOW < len(translation) else np.nan for i in steps])  # fmt: skip
        touching[outcome].append([force[i] > 0 if i < len(force) else np.nan for i in steps])
        grasps[outcome].append(grasp_step)
        contacts[outcome].append(np.nonzero(force > 0)[0].max() - grasp_step)
        lengths[outcome].append(length)
    return {o: {"speed": np.nanmean(speeds[o], axis=0), "touching": np.nanmean(np.array(touching[o], float), axis=0),
                "count": len(speeds[o]), "grasp": np.median(grasps[o]), "contact": np.median(contacts[o]),
                "length": np.median(lengths[o])}
            for o in OUTCOMES if speeds[o]}  # fmt: skip


def main(cells: list[str]) -> None:
    results = {obj: profiles(Path(eval_dir) / "eval.mcap") for obj, eval_dir in (c.split("=", 1) for c in cells)}
    print("## The carry after the grasp (closing speed on the target [m/s]; share with the giver touching)\n")
    print("| object | episodes | " + " | ".join(f"+{o}" for o in OFFSETS) + " |")
    print("|---|---|" + "---:|" * len(OFFSETS))
    for obj, by_outcome in results.items():
        for outcome, r in by_outcome.items():
            print(f"| {obj} | {r['count']} {outcome}: speed | " + " | ".join(f"{s:.2f}" for s in r["speed"]) + " |")
            print(f"| {obj} | touching | " + " | ".join(f"{t:.2f}" for t in r["touching"]) + " |")
    print("\n## Medians [steps]: the grasp's step, from it to the giver hand's last contact, the episode's length\n")
    print("| object | outcome | grasp step | giver contact after the grasp | length |")
    print("|---|---|---:|---:|---:|")
    for obj, by_outcome in results.items():
        for outcome, r in by_outcome.items():
            print(f"| {obj} | {outcome} | {r['grasp']:.0f} | {r['contact']:.1f} | {r['length']:.0f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
