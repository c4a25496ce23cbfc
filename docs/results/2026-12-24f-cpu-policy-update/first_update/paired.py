"""The first actor update's effect on the same 1,024 held-out episodes: episodes the imitation handed over and
the updated actor did not ("lost"), and the reverse ("won"), with an exact two-sided McNemar test.

``cd docs/results/2026-12-24f-cpu-policy-update/first_update && python paired.py > paired.md``
"""

import csv
import math
from pathlib import Path

HERE = Path(__file__).parent
TOTAL_SUCCESS = ("success", "indetermination")
RUNS = {  # eval dir prefix: the run's set-up (all stopped after iteration 10, the first actor update)
    "lr1e4": "std 0.02, no expert, a success ends the episode, unclipped; learning rate 1e-4 (the recipe's)",
    "lr1e5": "the same, learning rate 1e-5",
    "recipe_lr1e4": "the recipe (`experiment=four_objects`: std 0.05, the expert term, success as a time-out)",
    "recipe_lr1e5": "the recipe, learning rate 1e-5",
    "recipe_noexpert": "the recipe without the expert term (`expert.coef=0`), learning rate 1e-4",
}


def handed_over(eval_dir: Path) -> dict[tuple[int, int], bool]:
    with open(eval_dir / "outcomes.csv") as rows:  # eval.json's episode_records, only their outcomes
        return {(int(r["world"]), int(r["episode"])): r["outcome"] in TOTAL_SUCCESS for r in csv.DictReader(rows)}


def mcnemar_p(lost: int, won: int) -> float:
    n, k = lost + won, min(lost, won)
    return min(1.0, 2 * sum(math.comb(n, i) for i in range(k + 1)) / 2**n) if n else 1.0


def comparison_cells(before: dict[tuple[int, int], bool], after: dict[tuple[int, int], bool]) -> str:
    """The table cells "before's total success | after's | lost | won | McNemar p" of two evaluations' episodes.

    Raises:
        ValueError: the two evaluations hold different episodes.
    """
    if before.keys() != after.keys():
        only_one = min(before.keys() ^ after.keys())
        raise ValueError(f"the two evaluations hold different episodes ({len(before)} and {len(after)}; "
                         f"(world, episode) {only_one} is in one only)")  # fmt: skip
    lost = sum(before[k] and not after[k] for k in before)
    won = sum(after[k] and not before[k] for k in before)
    share = 100 / len(before)
    return (
        f"{share * sum(before.values()):.1f} % | {share * sum(after.values()):.1f} % | "
        f"{lost} | {won} | {mcnemar_p(lost, won):.2g}"
    )


def main() -> None:
    print("| object | run | imitation | after | lost | won | McNemar p |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for obj in ("cylinder", "short_cylinder"):
        before = handed_over(HERE / f"ev_imit_{obj}")
        for run, label in RUNS.items():
            if not (HERE / f"ev_{run}_{obj}").is_dir():
                continue  # the recipe's runs were evaluated on the cylinder only
            print(f"| {obj} | {label} | {comparison_cells(before, handed_over(HERE / f'ev_{run}_{obj}'))} |")


if __name__ == "__main__":  # the twenty-ninth session's paired.py imports the helpers
    main()
