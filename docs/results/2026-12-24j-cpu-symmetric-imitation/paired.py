"""The four-object imitations with the grasp frame fixed and turned by the object's symmetry, on the cylinders'
1,024 held-out episodes (CPU, deterministic): episode by episode (exact McNemar test), on the starts that fail most
(the giver pitched below -0.36 rad or yawed above +0.18 rad) and elsewhere, and the endings.

``cd docs/results/2026-12-24j-cpu-symmetric-imitation && python paired.py > paired.md``
"""

import csv
import sys
from collections import Counter
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent / "2026-12-24f-cpu-policy-update" / "first_update"))
from paired import comparison_cells, handed_over  # noqa: E402  (the twenty-eighth session's paired.py)

OBJECTS = ("cylinder", "short_cylinder")
STANDING = HERE.parent / "2026-12-24f-cpu-policy-update" / "first_update"  # the standing imitation's evaluations
ACTORS = {  # name: eval dir pattern
    "fixed frame, trained without the inset": str(STANDING / "ev_imit_{}"),
    "fixed frame": str(HERE / "ev_imit_fixed_{}"),
    "symmetric frame": str(HERE / "ev_imit_sym_{}"),
}
HARD = {"pitch": -0.36, "yaw": 0.18}  # below, above (docs/benchmarks.md, "Where the cylinder fails")
STARTS = HERE.parent / "2026-12-24i-h200-bonus-seeds" / "cpu_eval" / "ev_scripted_{}"  # the starts, recorded


def read_rows(eval_dir: str) -> dict[tuple[int, int], dict]:
    with open(Path(eval_dir) / "outcomes.csv", newline="") as f:
        return {(int(r["world"]), int(r["episode"])): r for r in csv.DictReader(f)}


PAIRS = (("fixed frame", "symmetric frame"), ("fixed frame, trained without the inset", "fixed frame"),
         ("fixed frame, trained without the inset", "symmetric frame"))  # (earlier, later)
print("## Episode by episode (total success; lost, won: episodes only the earlier, only the later handed over)\n")
print("| object | earlier | later | earlier's | later's | lost | won | McNemar p |")
print("|---|---|---|---:|---:|---:|---:|---:|")
for obj in OBJECTS:
    for earlier, later in PAIRS:
        cells = comparison_cells(*(handed_over(Path(ACTORS[name].format(obj))) for name in (earlier, later)))
        print(f"| {obj} | {earlier} | {later} | {cells} |")

print("\n## Total success (clean successes in brackets) on the hard starts and the others\n")
print("| object | actor | hard starts | the others |")
print("|---|---|---:|---:|")
for obj in OBJECTS:
    starts = read_rows(str(STARTS).format(obj))
    keys = sorted(starts)
    hard = np.array([float(starts[k]["pitch"]) < HARD["pitch"] or float(starts[k]["yaw"]) > HARD["yaw"] for k in keys])
    for name, pattern in ACTORS.items():
        rows = read_rows(pattern.format(obj))
        total = np.array([rows[k]["outcome"] != "fail" for k in keys])
        clean = np.array([rows[k]["outcome"] == "success" for k in keys])
        cells = [f"{100 * total[m].mean():.1f} % ({100 * clean[m].mean():.1f})" for m in (hard, ~hard)]
        print(f"| {obj} | {name} | {cells[0]} | {cells[1]} |")

print("\n## Endings (of 1,024)\n")
with_endings = {(obj, name): pattern.format(obj) for obj in OBJECTS for name, pattern in ACTORS.items()
                if "ending" in next(iter(read_rows(pattern.format(obj)).values()))}  # fmt: skip
endings = {key: Counter(r["ending"] for r in read_rows(path).values()) for key, path in with_endings.items()}
names = sorted(set().union(*endings.values()), key=lambda e: (-sum(c[e] for c in endings.values()), e))
print("| ending | " + " | ".join(f"{obj}, {name}" for obj, name in endings) + " |")
print("|---|" + "---:|" * len(endings))
for name in names:
    print(f"| {name} | " + " | ".join(str(c[name]) for c in endings.values()) + " |")
