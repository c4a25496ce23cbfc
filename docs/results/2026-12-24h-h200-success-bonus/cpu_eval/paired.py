"""The GPU runs' last checkpoints on the CPU, on the same 1,024 held-out episodes as the imitation they started
from: episodes the earlier actor handed over and the later did not ("lost"), the reverse ("won"), an exact
two-sided McNemar test; then, per evaluation, the object's largest speed in the giver's palm frame while the giver
touched it, over the handovers (an interpenetration above 0.5 m/s).

``cd docs/results/2026-12-24h-h200-success-bonus/cpu_eval && python paired.py > paired.md``
"""

import csv
import sys
from pathlib import Path

import numpy as np

from handover.evaluation import Thresholds

HERE = Path(__file__).parent
FIRST_UPDATE = HERE.parents[1] / "2026-12-24f-cpu-policy-update" / "first_update"
sys.path.insert(0, str(FIRST_UPDATE))
from paired import TOTAL_SUCCESS, comparison_cells, handed_over  # noqa: E402  (the twenty-eighth session's paired.py)

CYLINDERS = ("cylinder", "short_cylinder")
OBJECTS = ("prism", "short_prism", *CYLINDERS)
LABELS = {  # eval dir infix: the actor
    "imit": "the imitation",
    "b300_238": "A (bonus 300), iteration 238",
    "b3000_239": "B (bonus 3,000), iteration 239",
}
# (object, perturbation, earlier, later): the static giver on the cylinders (the imitation's evaluations are the
# twenty-eighth session's), the moving giver on the four objects
PAIRS = (
    *((o, "none", earlier, later) for o in CYLINDERS
      for earlier, later in (("imit", "b300_238"), ("imit", "b3000_239"), ("b300_238", "b3000_239"))),
    *((o, "moving_giver", "imit", "b3000_239") for o in OBJECTS),
)  # fmt: skip
INTERPENETRATION_SPEED = Thresholds().interpenetration_speed  # [m/s] the evaluation's default


def eval_dir(run: str, obj: str, perturbation: str) -> Path:
    if perturbation == "none":
        return (FIRST_UPDATE if run == "imit" else HERE) / f"ev_{run}_{obj}"
    return HERE / f"ev_{run}_{obj}_moving"


def handover_speeds(directory: Path) -> np.ndarray:
    with open(directory / "outcomes.csv") as rows:
        handovers = [r for r in csv.DictReader(rows) if r["outcome"] in TOTAL_SUCCESS]
    return np.array([float(r["max_speed_in_giver_frame"]) for r in handovers])


print("| object | giver | earlier | later | earlier's total success | later's | lost | won | McNemar p |")
print("|---|---|---|---|---:|---:|---:|---:|---:|")
for obj, perturbation, earlier, later in PAIRS:
    cells = comparison_cells(
        handed_over(eval_dir(earlier, obj, perturbation)), handed_over(eval_dir(later, obj, perturbation))
    )
    print(f"| {obj} | {perturbation} | {LABELS[earlier]} | {LABELS[later]} | {cells} |")

print("\n## The handovers' largest speed in the giver's palm frame while it touched the object [m/s]\n")
print(f"| object | giver | actor | handovers | 10th pct | median | 90th | 99th | above {INTERPENETRATION_SPEED} |")
print("|---|---|---|---:|---:|---:|---:|---:|---:|")
evaluations = dict.fromkeys((o, p, run) for o, p, earlier, later in PAIRS for run in (earlier, later))
for obj, perturbation, run in evaluations:
    speeds = handover_speeds(eval_dir(run, obj, perturbation))
    cells = " | ".join(f"{q:.3f}" for q in np.percentile(speeds, (10, 50, 90, 99)))
    above = (speeds > INTERPENETRATION_SPEED).mean()
    print(f"| {obj} | {perturbation} | {LABELS[run]} | {len(speeds)} | {cells} | {100 * above:.1f} % |")
