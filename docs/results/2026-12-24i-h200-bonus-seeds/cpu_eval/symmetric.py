"""The scripted receiver with the grasp frame fixed on the object against the same receiver with
``task.symmetric_grasp=true`` (the frame turned about the long axis to the hand's nearest), on the cylinders'
1,024 held-out episodes: episode by episode (exact McNemar test), clean successes apart, on the starts that fail
most (the giver pitched below -0.36 rad or yawed above +0.18 rad) and elsewhere, and the endings.

``cd docs/results/2026-12-24i-h200-bonus-seeds/cpu_eval && python symmetric.py > symmetric.md``
"""

import csv
import sys
from collections import Counter
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parents[1] / "2026-12-24f-cpu-policy-update" / "first_update"))
from paired import comparison_cells, handed_over  # noqa: E402  (the twenty-eighth session's paired.py)

OBJECTS = ("cylinder", "short_cylinder")
FRAMES = {"fixed": "ev_scripted_{}", "symmetric": "ev_scripted_sym_{}"}


def read_rows(eval_dir: Path) -> list[dict]:
    with open(eval_dir / "outcomes.csv", newline="") as f:
        return list(csv.DictReader(f))


print("## Fixed against symmetric grasp frame, episode by episode (total success)\n")
print("| object | fixed | symmetric | lost | won | McNemar p |")
print("|---|---:|---:|---:|---:|---:|")
for obj in OBJECTS:
    fixed, symmetric = (handed_over(HERE / pattern.format(obj)) for pattern in FRAMES.values())
    print(f"| {obj} | {comparison_cells(fixed, symmetric)} |")

print("\n## Total success (clean successes in brackets) on the hard starts and the others\n")
print("| object | frame | hard starts | total | the others | total |")
print("|---|---|---:|---:|---:|---:|")
for obj in OBJECTS:
    for frame, pattern in FRAMES.items():
        rows = read_rows(HERE / pattern.format(obj))
        pitch, yaw = (np.array([float(r[c]) for r in rows]) for c in ("pitch", "yaw"))
        hard = (pitch < -0.36) | (yaw > 0.18)
        total = np.array([r["outcome"] != "fail" for r in rows])
        clean = np.array([r["outcome"] == "success" for r in rows])
        cells = [f"{100 * total[m].mean():.1f} % ({100 * clean[m].mean():.1f})" for m in (hard, ~hard)]
        print(f"| {obj} | {frame} | {hard.sum()} | {cells[0]} | {(~hard).sum()} | {cells[1]} |")

print("\n## Endings (of 1,024)\n")
endings = {(obj, frame): Counter(r["ending"] for r in read_rows(HERE / pattern.format(obj)))
           for obj in OBJECTS for frame, pattern in FRAMES.items()}  # fmt: skip
names = sorted(set().union(*endings.values()), key=lambda e: (-sum(c[e] for c in endings.values()), e))
print("| ending | " + " | ".join(f"{obj}, {frame}" for obj, frame in endings) + " |")
print("|---|" + "---:|" * len(endings))
for name in names:
    print(f"| {name} | " + " | ".join(str(c[name]) for c in endings.values()) + " |")
