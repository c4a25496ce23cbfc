"""The slip-penalty recipe from seed 0's failure-weighted imitation at PPO seeds 0 (A) and 1 (B), both on an H100
(docs/results/ppo_summary.py), beside the same recipe and seeds from the uniform draw's imitation: the
thirty-fourth session's seed 0 (an H200) and the thirty-sixth's seed 1 (an H100). The start is the one change.
The fortieth session resumed A and B from iteration 261 to 356 and 355; the uniform runs stop at 292 and 261.

``cd docs/results/2026-12-25e-h100-fw-recipe && python summary.py > summary.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from ppo_summary import Run, print_summary  # noqa: E402

SPANS = ((20, 60), (100, 140), (200, 262))
RESUMED_SPANS = (*SPANS, (300, 356))  # B stopped at 355
print_summary(HERE, {
    "ppo_a": Run("fw start, seed 0, H100", (0, 20), RESUMED_SPANS),
    "ppo_b": Run("fw start, seed 1, H100", (0, 20), RESUMED_SPANS),
    "../2026-12-24m-h200-slip-penalty/ppo_b": Run("uniform start, seed 0, H200", (0, 20), SPANS),
    "../2026-12-25a-h100-touch-ppo/ppo_b": Run("uniform start, seed 1, H100", (0, 20), SPANS),
})  # fmt: skip
