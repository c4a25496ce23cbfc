"""The two runs' last checkpoints against the symmetric-frame imitation and the thirty-second session's A, on each
object's 1,024 held-out episodes and under the moving giver (CPU, deterministic; the thirty-first session's
``compare.py`` tables). B against that A is ``reward.success_bonus_needs_clean`` alone (same set-up, seed and
start) and A against it is the option added later, so both are compared with it on clean successes (no
indetermination) as well as on total ones.

``cd docs/results/2026-12-24l-h100-clean-bonus-ppo/cpu_eval && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import print_by_hardness, print_endings, print_paired  # noqa: E402

OBJECTS = ("prism", "short_prism", "cylinder", "short_cylinder")
IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
IMITATION_NAME, UNCLEAN_NAME = "the imitation", "24k's A, iteration 261"
PATTERNS = {
    IMITATION_NAME: IMITATION / "ev_imit_sym_{}",
    UNCLEAN_NAME: RESULTS / "2026-12-24k-h200-symmetric-ppo" / "cpu_eval" / "ev_a261_{}",
    "B, clean bonus from the imitation, iteration 240": HERE / "ev_b240_{}",
    "A, clean bonus from 24k's A, iteration 501": HERE / "ev_a501_{}",
}
B_NAME, A_NAME = list(PATTERNS)[2:]


def evaluated(cells: dict) -> dict:
    """The cells evaluated: under the moving giver the imitation has the cylinders only, and A none."""
    return {key: path for key, path in cells.items() if (path / "outcomes.csv").exists()}


ACTORS = evaluated({(obj, name): Path(str(pattern).format(obj)) for obj in OBJECTS
                    for name, pattern in PATTERNS.items()})  # fmt: skip
MOVING = evaluated({(f"{obj} moving", name): Path(f"{pattern}_moving".format(obj)) for obj in OBJECTS
                    for name, pattern in PATTERNS.items()})  # fmt: skip
CELLS = {**ACTORS, **MOVING}
PAIRS = [(IMITATION_NAME, later) for later in list(PATTERNS)[1:]] + [(UNCLEAN_NAME, B_NAME), (UNCLEAN_NAME, A_NAME)]
CONDITIONS = list(dict.fromkeys(obj for obj, _ in CELLS))  # each object, then each under the moving giver
PAIRED = [(obj, earlier, later, CELLS[obj, earlier], CELLS[obj, later]) for obj in CONDITIONS
          for earlier, later in PAIRS if (obj, earlier) in CELLS and (obj, later) in CELLS]  # fmt: skip
print_paired(PAIRED)
print()
print_paired(PAIRED, clean=True)
print_by_hardness(ACTORS, {obj: IMITATION / f"ev_imit_fixed_{obj}" for obj in OBJECTS})  # the recorded starts
print_endings(CELLS)
