"""The two runs side by side (docs/results/ppo_summary.py).

``cd docs/results/2026-12-24h-h200-success-bonus && python summary.py > summary.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from ppo_summary import Run, print_summary  # noqa: E402

SPANS = ((20, 60), (100, 140), (200, 239))  # critic_warmup_iterations=20: iterations 0-19 train the critic only
print_summary(HERE, {"ppo_a": Run("bonus 300", (0, 20), SPANS), "ppo_b": Run("bonus 3,000", (0, 20), SPANS)})
