"""The two runs' last checkpoints on each object's 1,024 held-out episodes and under the moving giver (CPU,
deterministic; the thirty-first session's ``compare.py`` tables), against the thirty-fourth session's B, whose
set-up both share: A (touch, from the touch imitation) against it is the touch inputs, B (seed 1, from the same
imitation) the training seed. Each run is also compared with the imitation it started from.

``cd docs/results/2026-12-25a-h100-touch-ppo/cpu_eval && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import print_study  # noqa: E402

IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
IMITATION_NAME, TOUCH_IMITATION_NAME = "the imitation (17 values)", "the touch imitation"
SEED0_NAME = "24m's B, 17 values, seed 0, iteration 292"
A_NAME, B_NAME = "A, touch, seed 0, iteration 261", "B, 17 values, seed 1, iteration 261"
PATTERNS = {  # under the moving giver the imitations have the cylinders only (the 17 values') or none (touch)
    IMITATION_NAME: IMITATION / "ev_imit_sym_{}",
    TOUCH_IMITATION_NAME: RESULTS / "2026-12-24n-cpu-grip-observed" / "ev_imit_touch_{}",
    SEED0_NAME: RESULTS / "2026-12-24m-h200-slip-penalty" / "cpu_eval" / "ev_b292_{}",
    A_NAME: HERE / "ev_a261_{}",
    B_NAME: HERE / "ev_b261_{}",
}
PAIRS = [(SEED0_NAME, A_NAME), (SEED0_NAME, B_NAME), (TOUCH_IMITATION_NAME, A_NAME), (IMITATION_NAME, B_NAME),
         (B_NAME, A_NAME)]  # fmt: skip
print_study(PATTERNS, PAIRS, starts=IMITATION / "ev_imit_fixed_{}")  # the recorded starts
