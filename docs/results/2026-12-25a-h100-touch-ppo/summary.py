"""The two runs side by side (docs/results/ppo_summary.py), with the thirty-fourth session's B, whose set-up both
share (the slip penalty on top of the clean bonus). A starts from the touch imitation (``task.touch_obs=true``,
actor and critic on ``[policy, touch]``), seed 0: against 24m's B it is the touch inputs alone. B starts from the
17 values' imitation with seed 1: against 24m's B it is the seed alone. All three warm the critic up for 20
iterations.

``cd docs/results/2026-12-25a-h100-touch-ppo && python summary.py > summary.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from ppo_summary import Run, print_summary  # noqa: E402

SPANS = ((20, 60), (100, 140), (200, 262))
print_summary(HERE, {
    "ppo_a": Run("touch, seed 0", (0, 20), SPANS),
    "ppo_b": Run("17 values, seed 1", (0, 20), SPANS),
    "../2026-12-24m-h200-slip-penalty/ppo_b": Run("17 values, seed 0, H200", (0, 20), (*SPANS, (262, 293))),
})  # fmt: skip
