"""The two runs' last checkpoints against the symmetric-frame imitation and the thirty-second session's A, on each
object's 1,024 held-out episodes and under the moving giver (CPU, deterministic; the thirty-first session's
``compare.py`` tables). B against that A is ``reward.success_bonus_needs_clean`` alone (same set-up, seed and
start) and A against it is the option added later, so both are compared with it on clean successes (no
indetermination) as well as on total ones.

``cd docs/results/2026-12-24l-h100-clean-bonus-ppo/cpu_eval && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import print_study  # noqa: E402

IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
IMITATION_NAME, UNCLEAN_NAME = "the imitation", "24k's A, iteration 261"
B_NAME, A_NAME = "B, clean bonus from the imitation, iteration 240", "A, clean bonus from 24k's A, iteration 501"
PATTERNS = {  # under the moving giver the imitation has the cylinders only, and A none
    IMITATION_NAME: IMITATION / "ev_imit_sym_{}",
    UNCLEAN_NAME: RESULTS / "2026-12-24k-h200-symmetric-ppo" / "cpu_eval" / "ev_a261_{}",
    B_NAME: HERE / "ev_b240_{}",
    A_NAME: HERE / "ev_a501_{}",
}
PAIRS = [(IMITATION_NAME, later) for later in list(PATTERNS)[1:]] + [(UNCLEAN_NAME, B_NAME), (UNCLEAN_NAME, A_NAME)]
print_study(PATTERNS, PAIRS, starts=IMITATION / "ev_imit_fixed_{}")  # the recorded starts
