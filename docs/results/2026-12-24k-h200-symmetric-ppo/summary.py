"""The two runs side by side (docs/results/ppo_summary.py): PPO from the symmetric-frame imitation with the
thirty-first session's set-up and ``task.symmetric_grasp=true``, A with the uniform reset draw and B with
``curriculum=failure_weighted``. Both warm the critic up for 20 iterations.

``cd docs/results/2026-12-24k-h200-symmetric-ppo && python summary.py > summary.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from ppo_summary import Run, print_summary  # noqa: E402

print_summary(HERE, {
    "ppo_a": Run("uniform draw", (0, 20), ((20, 60), (100, 140), (220, 262))),
    "ppo_b": Run("failure_weighted", (0, 20), ((20, 60), (100, 140), (210, 251))),
})  # fmt: skip
