"""The two runs side by side (docs/results/ppo_summary.py): A, the thirtieth session's B continued from its iteration
239 (no warm-up: the critic came with the checkpoint; its first span skips the 20 iterations after the resume,
whose first episodes are the ones that ended soonest), and B, the same set-up from the imitation with seed 1.

``cd docs/results/2026-12-24i-h200-bonus-seeds && python summary.py > summary.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from ppo_summary import Run, print_summary  # noqa: E402

print_summary(HERE, {
    "ppo_a": Run("B continued", None, ((260, 300), (340, 380), (420, 462))),
    "ppo_b": Run("seed 1", (0, 20), ((20, 60), (100, 140), (180, 222))),
})  # fmt: skip
