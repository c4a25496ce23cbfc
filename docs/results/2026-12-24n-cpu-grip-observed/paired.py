"""The four-object imitation with the actor seeing its own grip (``touch``) or every privileged value (``critic``)
against the symmetric-frame imitation it differs from only there, on each object's 1,024 held-out episodes (CPU,
deterministic; the thirty-first session's ``compare.py`` tables); seed 1 of the 17 values' and touch's imitations
beside seed 0's, which shows how far two imitations of one set-up differ.

``cd docs/results/2026-12-24n-cpu-grip-observed && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE.parent
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import print_study  # noqa: E402

IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
PLAIN, TOUCH, PRIVILEGED = "the 17 values", "touch: the 17 and the grip (54)", "privileged: the 17 and critic (85)"
PLAIN_S1, TOUCH_S1 = "the 17 values, seed 1", "touch, seed 1"
PATTERNS = {
    PLAIN: IMITATION / "ev_imit_sym_{}",
    TOUCH: HERE / "ev_imit_touch_{}",
    PRIVILEGED: HERE / "ev_imit_priv_{}",
    PLAIN_S1: HERE / "ev_imit_sym_s1_{}",
    TOUCH_S1: HERE / "ev_imit_touch_s1_{}",
}
PAIRS = [(PLAIN, TOUCH), (PLAIN, PRIVILEGED), (TOUCH, PRIVILEGED), (PLAIN_S1, TOUCH_S1), (PLAIN, PLAIN_S1),
         (TOUCH, TOUCH_S1)]  # fmt: skip
print_study(PATTERNS, PAIRS, starts=IMITATION / "ev_imit_fixed_{}")  # the recorded starts
