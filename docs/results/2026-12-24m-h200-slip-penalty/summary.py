"""The two runs side by side (docs/results/ppo_summary.py): PPO with ``reward.slip_penalty=1000`` (1,000 subtracted
on the step the object first slips through the giver's fingers) on top of the thirty-third session's B set-up
(``reward.success_bonus_needs_clean=true``). A goes on from that B (2026-12-24l-h100-clean-bonus-ppo/ppo_b/
model_240.pt), B starts from the symmetric-frame imitation with that B's seed, so that B against that B is the
penalty alone. B warms the critic up for 20 iterations; A's resume does not.

``cd docs/results/2026-12-24m-h200-slip-penalty && python summary.py > summary.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from ppo_summary import Run, print_summary  # noqa: E402

print_summary(HERE, {
    "ppo_a": Run("slip penalty, from 24l's B", None, ((241, 281), (380, 420), (499, 539))),
    "ppo_b": Run("slip penalty, from the imitation", (0, 20), ((20, 60), (100, 140), (200, 241), (241, 293))),
})  # fmt: skip
