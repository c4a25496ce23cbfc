"""The slip-penalty recipe from seed 0's failure-weighted imitation at PPO seeds 0 (A) and 1 (B), at iteration 261 and
resumed to 356 (A) and 355 (B), on each object's 1,024 held-out episodes and under the moving giver (CPU,
deterministic; the thirty-first session's ``compare.py`` tables): first the two seeds' total success and
indetermination at 261 with their mean, then each episode by episode against the same PPO seed from the uniform
draw's imitation (the thirty-fourth session's B for seed 0, the thirty-sixth's B for seed 1), against the imitation
it started from, that imitation against the uniform one, and each run's later checkpoint against its earlier.

``cd docs/results/2026-12-25e-h100-fw-recipe/cpu_eval && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import print_seed_spread, print_study  # noqa: E402

UNIFORM_IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
ACTORS = {  # name: eval-dir pattern
    "uniform imitation (seed 0)": UNIFORM_IMITATION / "ev_imit_sym_{}",
    "fw imitation (seed 0)": RESULTS / "2026-12-25d-cpu-failure-weighted-imitation" / "ev_imit_sym_s0_fw_{}",
    "uniform start, PPO seed 0 (24m's B)": RESULTS / "2026-12-24m-h200-slip-penalty" / "cpu_eval" / "ev_b292_{}",
    "uniform start, PPO seed 1 (25a's B)": RESULTS / "2026-12-25a-h100-touch-ppo" / "cpu_eval" / "ev_b261_{}",
    "fw start, PPO seed 0 (A)": HERE / "ev_a261_{}",
    "fw start, PPO seed 1 (B)": HERE / "ev_b261_{}",
    "fw start, PPO seed 0 (A, it. 356)": HERE / "ev_a356_{}",
    "fw start, PPO seed 1 (B, it. 355)": HERE / "ev_b355_{}",
}
UNIFORM_IMIT, FW_IMIT, UNIFORM_0, UNIFORM_1, FW_0, FW_1, FW_0_LONG, FW_1_LONG = ACTORS

print_seed_spread("The failure-weighted start at two PPO seeds", {name: ACTORS[name] for name in (FW_0, FW_1)})
PAIRS = [
    (UNIFORM_0, FW_0),
    (UNIFORM_1, FW_1),
    (FW_IMIT, FW_0),
    (FW_IMIT, FW_1),
    (UNIFORM_IMIT, FW_IMIT),
    (FW_0, FW_0_LONG),
    (FW_1, FW_1_LONG),
    (UNIFORM_0, FW_0_LONG),
    (UNIFORM_1, FW_1_LONG),
]
print_study(ACTORS, PAIRS, starts=UNIFORM_IMITATION / "ev_imit_fixed_{}")  # the recorded starts
