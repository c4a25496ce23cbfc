"""The four-object imitations with the grasp frame fixed and turned by the object's symmetry on each object's 1,024
held-out episodes, and the standing imitation on the cylinders' (CPU, deterministic; the thirty-first session's
``compare.py`` tables: episode by episode, on the hard starts and the others, by ending).

``cd docs/results/2026-12-24j-cpu-symmetric-imitation && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
CPU_EVAL = HERE.parent / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"
sys.path.insert(0, str(CPU_EVAL))
from compare import print_by_hardness, print_endings, print_paired  # noqa: E402

OBJECTS = ("prism", "short_prism", "cylinder", "short_cylinder")
CYLINDERS = OBJECTS[2:]  # the standing imitation's evaluations of these episodes
STANDING = HERE.parent / "2026-12-24f-cpu-policy-update" / "first_update"
PATTERNS = {
    "fixed frame, trained without the inset": STANDING / "ev_imit_{}",
    "fixed frame": HERE / "ev_imit_fixed_{}",
    "symmetric frame": HERE / "ev_imit_sym_{}",
}
ACTORS = {(obj, name): Path(str(pattern).format(obj)) for obj in OBJECTS for name, pattern in PATTERNS.items()
          if obj in CYLINDERS or pattern.parent == HERE}  # fmt: skip
STANDING_MOVING = HERE.parent / "2026-12-24h-h200-success-bonus" / "cpu_eval"  # the thirtieth session's
PAIRS = (("fixed frame", "symmetric frame"), ("fixed frame, trained without the inset", "fixed frame"),
         ("fixed frame, trained without the inset", "symmetric frame"))  # (earlier, later)
PAIRED = [(obj, a, b, ACTORS[obj, a], ACTORS[obj, b]) for obj in OBJECTS for a, b in PAIRS if (obj, a) in ACTORS]
PAIRED += [(f"{obj} moving", *PAIRS[2], STANDING_MOVING / f"ev_imit_{obj}_moving", HERE / f"ev_imit_sym_{obj}_moving")
           for obj in CYLINDERS]  # the cylinders under the moving giver

print_paired(PAIRED)
print_by_hardness(ACTORS, {obj: HERE / f"ev_imit_fixed_{obj}" for obj in OBJECTS})  # the recorded starts
print_endings(ACTORS)
