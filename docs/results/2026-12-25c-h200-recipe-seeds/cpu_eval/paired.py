"""The slip-penalty recipe at four training seeds from one imitation, on each object's 1,024 held-out episodes
and under the moving giver (CPU, deterministic; the thirty-first session's ``compare.py`` tables): first each
seed's total success and indetermination with the four seeds' mean and spread, then seeds 2 (A) and 3 (B) episode
by episode against seed 0 (the thirty-fourth session's B, the best actor so far), seed 1 (the thirty-sixth's B)
and the imitation all four started from.

``cd docs/results/2026-12-25c-h200-recipe-seeds/cpu_eval && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import print_seed_spread, print_study  # noqa: E402

IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
IMITATION_NAME = "the imitation (17 values, seed 0)"
SEEDS = {  # training seed: (name, eval-dir pattern)
    0: ("seed 0, 24m's B, iteration 292", RESULTS / "2026-12-24m-h200-slip-penalty" / "cpu_eval" / "ev_b292_{}"),
    1: ("seed 1, 25a's B, iteration 261", RESULTS / "2026-12-25a-h100-touch-ppo" / "cpu_eval" / "ev_b261_{}"),
    2: ("seed 2, A, iteration 281", HERE / "ev_a281_{}"),
    3: ("seed 3, B, iteration 281", HERE / "ev_b281_{}"),
}
SEED_PATTERNS = {name: pattern for name, pattern in SEEDS.values()}

print_seed_spread("The four seeds", SEED_PATTERNS)
PATTERNS = {IMITATION_NAME: IMITATION / "ev_imit_sym_{}", **SEED_PATTERNS}
A_NAME, B_NAME, SEED0_NAME, SEED1_NAME = (SEEDS[s][0] for s in (2, 3, 0, 1))
PAIRS = [(SEED0_NAME, A_NAME), (SEED0_NAME, B_NAME), (SEED1_NAME, A_NAME), (SEED1_NAME, B_NAME),
         (IMITATION_NAME, A_NAME), (IMITATION_NAME, B_NAME)]  # fmt: skip
print_study(PATTERNS, PAIRS, starts=IMITATION / "ev_imit_fixed_{}")  # the recorded starts
