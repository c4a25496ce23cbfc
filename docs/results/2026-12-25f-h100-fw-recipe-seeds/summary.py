"""The slip-penalty recipe from seed 0's failure-weighted imitation at PPO seeds 2 (A) and 3 (B), both on an H100, to
iteration 260 (docs/results/ppo_summary.py): first the failure-weighted start's four seeds (these two and the
thirty-eighth session's 0 and 1) against the uniform start's four (the thirty-fourth session's seed 0, the
thirty-sixth's seed 1, the thirty-seventh's seeds 2 and 3) at iteration 180 and at iteration 260, the last
evaluation all eight have, then the tables of these runs beside the uniform start's same seeds.

``cd docs/results/2026-12-25f-h100-fw-recipe-seeds && python summary.py > summary.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent))
from ppo_summary import Run, print_groups_at, print_summary  # noqa: E402

SEED_GROUPS = {
    "failure-weighted start": {
        "../2026-12-25e-h100-fw-recipe/ppo_a": "seed 0, H100",
        "../2026-12-25e-h100-fw-recipe/ppo_b": "seed 1, H100",
        "ppo_a": "seed 2, H100",
        "ppo_b": "seed 3, H100",
    },
    "uniform start": {
        "../2026-12-24m-h200-slip-penalty/ppo_b": "seed 0, H200",
        "../2026-12-25a-h100-touch-ppo/ppo_b": "seed 1, H100",
        "../2026-12-25c-h200-recipe-seeds/ppo_a": "seed 2, H200",
        "../2026-12-25c-h200-recipe-seeds/ppo_b": "seed 3, H200",
    },
}
print_groups_at(HERE, SEED_GROUPS, iterations=(180, 260))

SPANS = ((20, 60), (100, 140), (140, 185), (220, 261))
print_summary(HERE, {
    "ppo_a": Run("fw start, seed 2, H100", (0, 20), SPANS),
    "ppo_b": Run("fw start, seed 3, H100", (0, 20), SPANS),
    "../2026-12-25c-h200-recipe-seeds/ppo_a": Run("uniform start, seed 2, H200", (0, 20), SPANS),
    "../2026-12-25c-h200-recipe-seeds/ppo_b": Run("uniform start, seed 3, H200", (0, 20), SPANS),
})  # fmt: skip
