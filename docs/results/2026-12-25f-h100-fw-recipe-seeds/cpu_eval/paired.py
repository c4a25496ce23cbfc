"""The slip-penalty recipe from seed 0's failure-weighted imitation at PPO seeds 2 (A) and 3 (B), their checkpoints at
iterations 184 and 260, on each object's 1,024 held-out episodes and under the moving giver (CPU, deterministic; the
thirty-first session's ``compare.py`` tables): first the failure-weighted start's four PPO seeds at their last
checkpoints (the thirty-eighth session's seeds 0 and 1 at iteration 261, these at 260) and these two at 184, with
their means, then each episode by episode against the same PPO seed from the uniform draw's imitation (the
thirty-seventh session's A and B, at iteration 281), against the imitation it started from, and at 260 against 184.

``cd docs/results/2026-12-25f-h100-fw-recipe-seeds/cpu_eval && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import print_seed_spread, print_study  # noqa: E402

UNIFORM_SEEDS = RESULTS / "2026-12-25c-h200-recipe-seeds" / "cpu_eval"
FW_SEEDS_0_1 = RESULTS / "2026-12-25e-h100-fw-recipe" / "cpu_eval"
ACTORS = {  # name: eval-dir pattern
    "fw imitation (seed 0)": RESULTS / "2026-12-25d-cpu-failure-weighted-imitation" / "ev_imit_sym_s0_fw_{}",
    "uniform start, PPO seed 2 (25c's A, it. 281)": UNIFORM_SEEDS / "ev_a281_{}",
    "uniform start, PPO seed 3 (25c's B, it. 281)": UNIFORM_SEEDS / "ev_b281_{}",
    "fw start, PPO seed 2 (A, it. 184)": HERE / "ev_a184_{}",
    "fw start, PPO seed 3 (B, it. 184)": HERE / "ev_b184_{}",
    "fw start, PPO seed 2 (A, it. 260)": HERE / "ev_a260_{}",
    "fw start, PPO seed 3 (B, it. 260)": HERE / "ev_b260_{}",
}
FW_IMIT, UNIFORM_2, UNIFORM_3, FW_2_184, FW_3_184, FW_2, FW_3 = ACTORS
FW_LAST = {
    "fw start, PPO seed 0 (25e's A, it. 261)": FW_SEEDS_0_1 / "ev_a261_{}",
    "fw start, PPO seed 1 (25e's B, it. 261)": FW_SEEDS_0_1 / "ev_b261_{}",
    FW_2: ACTORS[FW_2],
    FW_3: ACTORS[FW_3],
}

print_seed_spread("The failure-weighted start at four PPO seeds, their last checkpoints", FW_LAST)
print_seed_spread(
    "The failure-weighted start at PPO seeds 2 and 3, iteration 184",
    {name: ACTORS[name] for name in (FW_2_184, FW_3_184)},
)
PAIRS = [
    (UNIFORM_2, FW_2),
    (UNIFORM_3, FW_3),
    (FW_IMIT, FW_2),
    (FW_IMIT, FW_3),
    (FW_2_184, FW_2),
    (FW_3_184, FW_3),
    (UNIFORM_2, FW_2_184),
    (UNIFORM_3, FW_3_184),
    (FW_IMIT, FW_2_184),
    (FW_IMIT, FW_3_184),
]
UNIFORM_IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
print_study(ACTORS, PAIRS, starts=UNIFORM_IMITATION / "ev_imit_fixed_{}")  # the recorded starts
