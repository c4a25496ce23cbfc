"""The four-object imitations with the grasp frame fixed and turned by the object's symmetry, and the standing
imitation, on the cylinders' 1,024 held-out episodes (CPU, deterministic; the thirty-first session's
``compare.py`` tables: episode by episode, on the hard starts and the others, by ending).

``cd docs/results/2026-12-24j-cpu-symmetric-imitation && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
CPU_EVAL = HERE.parent / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"
sys.path.insert(0, str(CPU_EVAL))
from compare import print_by_hardness, print_endings, print_paired  # noqa: E402

OBJECTS = ("cylinder", "short_cylinder")
STANDING = HERE.parent / "2026-12-24f-cpu-policy-update" / "first_update"  # the standing imitation's evaluations
PATTERNS = {
    "fixed frame, trained without the inset": STANDING / "ev_imit_{}",
    "fixed frame": HERE / "ev_imit_fixed_{}",
    "symmetric frame": HERE / "ev_imit_sym_{}",
}
ACTORS = {(obj, name): Path(str(pattern).format(obj)) for obj in OBJECTS for name, pattern in PATTERNS.items()}
PAIRS = (("fixed frame", "symmetric frame"), ("fixed frame, trained without the inset", "fixed frame"),
         ("fixed frame, trained without the inset", "symmetric frame"))  # (earlier, later)

print_paired([(obj, a, b, ACTORS[obj, a], ACTORS[obj, b]) for obj in OBJECTS for a, b in PAIRS])
print_by_hardness(ACTORS, {obj: CPU_EVAL / f"ev_scripted_{obj}" for obj in OBJECTS})  # the recorded starts
print_endings(ACTORS)
