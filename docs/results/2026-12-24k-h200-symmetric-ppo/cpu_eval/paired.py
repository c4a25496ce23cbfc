"""The two runs' last checkpoints against the symmetric-frame imitation they started from, on each object's 1,024
held-out episodes and under the moving giver (CPU, deterministic; the thirty-first session's
``compare.py`` tables: episode by episode, on the hard starts and the others, by ending).

``cd docs/results/2026-12-24k-h200-symmetric-ppo/cpu_eval && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import print_by_hardness, print_endings, print_paired  # noqa: E402

OBJECTS = ("prism", "short_prism", "cylinder", "short_cylinder")
IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
PATTERNS = {
    "the imitation": IMITATION / "ev_imit_sym_{}",
    "A, uniform draw, iteration 261": HERE / "ev_a261_{}",
    "B, failure_weighted, iteration 250": HERE / "ev_b250_{}",
}
ACTORS = {(obj, name): Path(str(pattern).format(obj)) for obj in OBJECTS for name, pattern in PATTERNS.items()}
MOVING = {(f"{obj} moving", name): Path(f"{pattern}_moving".format(obj)) for obj in OBJECTS
          for name, pattern in PATTERNS.items()}  # fmt: skip
MOVING = {key: path for key, path in MOVING.items() if (path / "outcomes.csv").exists()}  # the imitation's: cylinders
IMITATION_NAME, LATER = next(iter(PATTERNS)), list(PATTERNS)[1:]
print_paired([(obj, IMITATION_NAME, later, ACTORS[obj, IMITATION_NAME], ACTORS[obj, later])
              for obj in OBJECTS for later in LATER]
             + [(obj, IMITATION_NAME, later, MOVING[obj, IMITATION_NAME], MOVING[obj, later])
                for obj in dict.fromkeys(o for o, _ in MOVING) for later in LATER
                if (obj, IMITATION_NAME) in MOVING and (obj, later) in MOVING])  # fmt: skip
print_by_hardness(ACTORS, {obj: IMITATION / f"ev_imit_fixed_{obj}" for obj in OBJECTS})  # the recorded starts
print_endings({**ACTORS, **MOVING})
