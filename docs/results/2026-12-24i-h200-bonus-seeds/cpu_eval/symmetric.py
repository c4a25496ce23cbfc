"""The scripted receiver with the grasp frame fixed on the object against the same receiver with
``task.symmetric_grasp=true`` (the frame turned about the long axis to the hand's nearest), on the cylinders'
1,024 held-out episodes (``compare.py``'s tables).

``cd docs/results/2026-12-24i-h200-bonus-seeds/cpu_eval && python symmetric.py > symmetric.md``
"""

from pathlib import Path

from compare import print_by_hardness, print_endings, print_paired

HERE = Path(__file__).parent
OBJECTS = ("cylinder", "short_cylinder")
FRAMES = {"fixed": "ev_scripted_{}", "symmetric": "ev_scripted_sym_{}"}
ACTORS = {(obj, frame): HERE / pattern.format(obj) for obj in OBJECTS for frame, pattern in FRAMES.items()}

print_paired([(obj, "fixed", "symmetric", ACTORS[obj, "fixed"], ACTORS[obj, "symmetric"]) for obj in OBJECTS])
print_by_hardness(ACTORS, {obj: ACTORS[obj, "fixed"] for obj in OBJECTS})
print_endings(ACTORS)
