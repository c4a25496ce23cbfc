"""The slip-penalty recipe at four training seeds from one imitation, on each object's 1,024 held-out episodes
and under the moving giver (CPU, deterministic; the thirty-first session's ``compare.py`` tables): first each
seed's total success and indetermination with the four seeds' mean and spread, then seeds 2 (A) and 3 (B) episode
by episode against seed 0 (the thirty-fourth session's B, the best actor so far), seed 1 (the thirty-sixth's B)
and the imitation all four started from.

``cd docs/results/2026-12-25c-h200-recipe-seeds/cpu_eval && python paired.py > paired.md``
"""

import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import OBJECTS, print_study, read_rows  # noqa: E402

IMITATION = RESULTS / "2026-12-24j-cpu-symmetric-imitation"
IMITATION_NAME = "the imitation (17 values, seed 0)"
SEEDS = {  # training seed: (name, eval-dir pattern)
    0: ("seed 0, 24m's B, iteration 292", RESULTS / "2026-12-24m-h200-slip-penalty" / "cpu_eval" / "ev_b292_{}"),
    1: ("seed 1, 25a's B, iteration 261", RESULTS / "2026-12-25a-h100-touch-ppo" / "cpu_eval" / "ev_b261_{}"),
    2: ("seed 2, A, iteration 281", HERE / "ev_a281_{}"),
    3: ("seed 3, B, iteration 281", HERE / "ev_b281_{}"),
}


def outcome_rates(eval_dir: Path) -> tuple[float, float]:
    """Total success and indetermination, %."""
    outcomes = np.array([row["outcome"] for row in read_rows(eval_dir).values()])
    return 100 * float(np.mean(outcomes != "fail")), 100 * float(np.mean(outcomes == "indetermination"))


def print_seed_spread() -> None:
    print("## The four seeds: total success, indetermination in brackets; their mean ± the total's sample std\n")
    print("| giver | seed | " + " | ".join(OBJECTS) + " |")
    print("|---|---|" + "---:|" * len(OBJECTS))
    for giver, suffix in (("static", ""), ("moving", "_moving")):
        rates = {seed: [outcome_rates(Path(str(pattern).format(obj + suffix))) for obj in OBJECTS]
                 for seed, (_, pattern) in SEEDS.items()}  # fmt: skip
        for seed, (name, _) in SEEDS.items():
            print(f"| {giver} | {name} | " + " | ".join(f"{t:.1f} ({i:.1f})" for t, i in rates[seed]) + " |")
        per_object = np.array(list(rates.values()))  # seed, object, (total, indetermination)
        mean, std = per_object.mean(axis=0), per_object.std(axis=0, ddof=1)
        cells = [f"{mean[o, 0]:.1f} ({mean[o, 1]:.1f}) ± {std[o, 0]:.1f}" for o in range(len(OBJECTS))]
        print(f"| {giver} | mean ± std of the total | " + " | ".join(cells) + " |")
    print()


print_seed_spread()
PATTERNS = {IMITATION_NAME: IMITATION / "ev_imit_sym_{}", **{name: pattern for name, pattern in SEEDS.values()}}
A_NAME, B_NAME, SEED0_NAME, SEED1_NAME = (SEEDS[s][0] for s in (2, 3, 0, 1))
PAIRS = [(SEED0_NAME, A_NAME), (SEED0_NAME, B_NAME), (SEED1_NAME, A_NAME), (SEED1_NAME, B_NAME),
         (IMITATION_NAME, A_NAME), (IMITATION_NAME, B_NAME)]  # fmt: skip
print_study(PATTERNS, PAIRS, starts=IMITATION / "ev_imit_fixed_{}")  # the recorded starts
