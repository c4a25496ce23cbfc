"""The two runs' last checkpoints against the symmetric-frame imitation and the thirty-third session's B, on each
object's 1,024 held-out episodes and under the moving giver (CPU, deterministic; the thirty-first session's
``compare.py`` tables). B against that B is ``reward.slip_penalty=1000`` alone (same set-up, seed and start, 52
iterations longer) and A is that B trained on with the penalty, so both are compared with it on clean successes
(no indetermination) as well as on total ones.

``cd docs/results/2026-12-24m-h200-slip-penalty/cpu_eval && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import print_study  # noqa: E402

IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
IMITATION_NAME, NO_PENALTY_NAME = "the imitation", "24l's B, iteration 240"
B_NAME, A_NAME = "B, slip penalty from the imitation, iteration 292", "A, slip penalty from 24l's B, iteration 538"
PATTERNS = {  # under the moving giver the imitation has the cylinders only, and A none
    IMITATION_NAME: IMITATION / "ev_imit_sym_{}",
    NO_PENALTY_NAME: RESULTS / "2026-12-24l-h100-clean-bonus-ppo" / "cpu_eval" / "ev_b240_{}",
    B_NAME: HERE / "ev_b292_{}",
    A_NAME: HERE / "ev_a538_{}",
}
PAIRS = [(IMITATION_NAME, later) for later in list(PATTERNS)[1:]] + [(NO_PENALTY_NAME, B_NAME),
                                                                    (NO_PENALTY_NAME, A_NAME)]  # fmt: skip
print_study(PATTERNS, PAIRS, starts=IMITATION / "ev_imit_fixed_{}")  # the recorded starts
