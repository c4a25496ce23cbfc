"""The two runs side by side (docs/results/ppo_summary.py): PPO with ``reward.success_bonus_needs_clean=true`` (the
success bonus only for a handover without a giver slip), A going on from the thirty-second session's A
(2026-12-24k-h200-symmetric-ppo/ppo_a/model_261.pt) and B from the symmetric-frame imitation with that A's set-up
and seed, so that B against that A is the option alone. B warms the critic up for 20 iterations; A's resume does not.

``cd docs/results/2026-12-24l-h100-clean-bonus-ppo && python summary.py > summary.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from ppo_summary import Run, print_summary  # noqa: E402

print_summary(HERE, {
    "ppo_a": Run("clean bonus, from 24k's A", None, ((262, 302), (380, 420), (462, 502))),
    "ppo_b": Run("clean bonus, from the imitation", (0, 20), ((20, 60), (100, 140), (200, 241))),
})  # fmt: skip
