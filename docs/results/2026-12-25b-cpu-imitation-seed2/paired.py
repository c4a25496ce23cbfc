"""Three seeds of the four-object imitation with the 17 values (the symmetric frame, the 5 cm inset, three DAgger
rounds of 32 worlds per object; seed 0 is every PPO run's start since the thirty-second session) on each object's
1,024 held-out episodes (CPU, deterministic; the thirty-first session's ``compare.py`` tables): how far imitations
of one set-up differ. Beside them seed 2 with ``curriculum=failure_weighted`` in the DAgger rollouts (its short
objects evaluated in the thirty-seventh session).

``cd docs/results/2026-12-25b-cpu-imitation-seed2 && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE.parent
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import print_study  # noqa: E402

IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
SEED0, SEED1, SEED2, SEED2_FW = "seed 0", "seed 1", "seed 2", "seed 2, failure_weighted"
PATTERNS = {
    SEED0: IMITATION / "ev_imit_sym_{}",
    SEED1: RESULTS / "2026-12-24n-cpu-grip-observed" / "ev_imit_sym_s1_{}",
    SEED2: HERE / "ev_imit_sym_s2_{}",
    SEED2_FW: HERE / "ev_imit_sym_s2_fw_{}",
}
PAIRS = [(SEED0, SEED1), (SEED0, SEED2), (SEED1, SEED2), (SEED2, SEED2_FW), (SEED0, SEED2_FW)]
print_study(PATTERNS, PAIRS, starts=IMITATION / "ev_imit_fixed_{}")  # the recorded starts
