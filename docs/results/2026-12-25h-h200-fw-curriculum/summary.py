"""The slip-penalty recipe from seed 0's failure-weighted imitation with ``curriculum=failure_weighted`` in its
resets, PPO seed 0, alone on an H200, to iteration 69 (docs/results/ppo_summary.py), beside the same recipe and seed
with uniform resets (the thirty-eighth session's A, an H100 shared with its B) over the same iterations.

``cd docs/results/2026-12-25h-h200-fw-curriculum && python summary.py > summary.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from ppo_summary import Run, print_summary  # noqa: E402

SPANS = ((20, 45), (45, 70))
print_summary(HERE, {
    "ppo_a": Run("fw start, failure-weighted resets, seed 0, H200 alone", (0, 20), SPANS),
    "../2026-12-25e-h100-fw-recipe/ppo_a": Run("fw start, uniform resets, seed 0, H100 shared", (0, 20), SPANS),
})  # fmt: skip
