"""The slip-penalty recipe at four seeds from the 17 values' imitation (docs/results/ppo_summary.py): this
session's seeds 2 (A) and 3 (B) on an H200, the thirty-sixth's seed 1 on an H100 and the thirty-fourth's seed 0
on an H200. The four differ in the PPO seed alone; all warm the critic up for 20 iterations.

``cd docs/results/2026-12-25c-h200-recipe-seeds && python summary.py > summary.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from ppo_summary import Run, print_summary  # noqa: E402

SPANS = ((20, 60), (100, 140), (200, 262))
print_summary(HERE, {
    "ppo_a": Run("seed 2, H200", (0, 20), (*SPANS, (262, 282))),
    "ppo_b": Run("seed 3, H200", (0, 20), (*SPANS, (262, 282))),
    "../2026-12-25a-h100-touch-ppo/ppo_b": Run("seed 1, H100", (0, 20), SPANS),
    "../2026-12-24m-h200-slip-penalty/ppo_b": Run("seed 0, H200", (0, 20), (*SPANS, (262, 293))),
})  # fmt: skip
