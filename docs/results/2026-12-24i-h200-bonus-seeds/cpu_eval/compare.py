"""Tables comparing evaluations of the same 1,024 held-out episodes (CPU, deterministic), from their
``outcomes.csv`` (``outcomes.py``): episode by episode (the twenty-eighth session's exact McNemar test), on the
starts that fail most and the others, and by ending. ``symmetric.py`` here and the thirty-first session's
``2026-12-24j-cpu-symmetric-imitation/paired.py`` call them; ``print_study`` prints them all for a set of actors (the
``paired.py`` of ``2026-12-24l-h100-clean-bonus-ppo/cpu_eval`` and ``2026-12-24m-h200-slip-penalty/cpu_eval``);
``print_seed_spread`` lists one recipe's training seeds side by side (``2026-12-25c-h200-recipe-seeds/cpu_eval``,
``2026-12-25e-h100-fw-recipe/cpu_eval`` and ``2026-12-25f-h100-fw-recipe-seeds/cpu_eval``); ``read_rows`` also
serves ``2026-12-25g-cpu-prism-failures/by_start.py``.
"""

import csv
import sys
from collections import Counter
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parents[2]
sys.path.insert(0, str(RESULTS / "2026-12-24f-cpu-policy-update" / "first_update"))
from paired import comparison_cells, handed_over  # noqa: E402  (the twenty-eighth session's paired.py)

OBJECTS = ("prism", "short_prism", "cylinder", "short_cylinder")

HARD_PITCH, HARD_YAW = -0.36, 0.18
"""[rad] a start is hard with the giver pitched below HARD_PITCH or yawed above HARD_YAW: a third of the box, 60 %
of the imitation's cylinder failures (``by_start.md``)."""


def read_rows(eval_dir: Path) -> dict[tuple[int, int], dict]:
    with open(eval_dir / "outcomes.csv", newline="") as f:
        return {(int(r["world"]), int(r["episode"])): r for r in csv.DictReader(f)}


def clean_successes(eval_dir: Path) -> dict[tuple[int, int], bool]:
    """Each episode's success without an indetermination, the counterpart of ``handed_over``'s total success."""
    return {key: row["outcome"] == "success" for key, row in read_rows(eval_dir).items()}


def outcome_rates(eval_dir: Path) -> tuple[float, float]:
    """Total success and indetermination, %."""
    outcomes = np.array([row["outcome"] for row in read_rows(eval_dir).values()])
    return 100 * float(np.mean(outcomes != "fail")), 100 * float(np.mean(outcomes == "indetermination"))


def print_seed_spread(heading: str, seeds: dict[str, Path]) -> None:
    """Each of ``seeds`` (name: eval-dir pattern, as ``print_study``'s) static and under the moving giver, with their
    mean and the total success's sample std: one recipe's spread over its training seeds."""
    print(f"## {heading}: total success, indetermination in brackets; their mean ± the total's sample std\n")
    print("| giver | seed | " + " | ".join(OBJECTS) + " |")
    print("|---|---|" + "---:|" * len(OBJECTS))
    for giver, suffix in (("static", ""), ("moving", "_moving")):
        rates = {name: [outcome_rates(Path(f"{pattern}{suffix}".format(obj))) for obj in OBJECTS]
                 for name, pattern in seeds.items()}  # fmt: skip
        for name, cells in rates.items():
            print(f"| {giver} | {name} | " + " | ".join(f"{t:.1f} ({i:.1f})" for t, i in cells) + " |")
        per_object = np.array(list(rates.values()))  # seed, object, (total, indetermination)
        mean, std = per_object.mean(axis=0), per_object.std(axis=0, ddof=1)
        cells = [f"{mean[o, 0]:.1f} ({mean[o, 1]:.1f}) ± {std[o, 0]:.1f}" for o in range(len(OBJECTS))]
        print(f"| {giver} | mean ± std of the total | " + " | ".join(cells) + " |")
    print()


def print_paired(cells: list[tuple[str, str, str, Path, Path]], clean: bool = False) -> None:
    """Rows (object, earlier's name, later's name, earlier's eval dir, later's), compared on total success or, with
    ``clean``, on clean success."""
    counted = "clean success" if clean else "total success"
    print(f"## Episode by episode ({counted}; lost, won: episodes only the earlier, only the later handed over)\n")
    print("| object | earlier | later | earlier's | later's | lost | won | McNemar p |")
    print("|---|---|---|---:|---:|---:|---:|---:|")
    successes = clean_successes if clean else handed_over
    for obj, earlier, later, before, after in cells:
        print(f"| {obj} | {earlier} | {later} | {comparison_cells(successes(before), successes(after))} |")


def print_by_hardness(actors: dict[tuple[str, str], Path], starts: dict[str, Path]) -> None:
    """Total and clean success of each (object, name): eval dir, on the hard starts of the object's ``starts`` eval
    dir (one that recorded them) and the others."""
    print("\n## Total success (clean successes in brackets) on the hard starts and the others\n")
    print("| object | actor | hard starts | the others |")
    print("|---|---|---:|---:|")
    for (obj, name), eval_dir in actors.items():
        start_rows = read_rows(starts[obj])
        keys = sorted(start_rows)
        hard = np.array([float(start_rows[k]["pitch"]) < HARD_PITCH or float(start_rows[k]["yaw"]) > HARD_YAW
                         for k in keys])  # fmt: skip
        rows = read_rows(eval_dir)
        total = np.array([rows[k]["outcome"] != "fail" for k in keys])
        clean = np.array([rows[k]["outcome"] == "success" for k in keys])
        cells = [f"{100 * total[m].mean():.1f} % ({100 * clean[m].mean():.1f}) of {m.sum()}" for m in (hard, ~hard)]
        print(f"| {obj} | {name} | {cells[0]} | {cells[1]} |")


def print_endings(actors: dict[tuple[str, str], Path]) -> None:
    """The endings of each (object, name): eval dir whose outcomes.csv has them."""
    endings = {key: Counter(r["ending"] for r in read_rows(path).values()) for key, path in actors.items()
               if "ending" in next(iter(read_rows(path).values()))}  # fmt: skip
    names = sorted(set().union(*endings.values()), key=lambda e: (-sum(c[e] for c in endings.values()), e))
    print("\n## Endings (of 1,024)\n")
    print("| ending | " + " | ".join(f"{obj}, {name}" for obj, name in endings) + " |")
    print("|---|" + "---:|" * len(endings))
    for name in names:
        print(f"| {name} | " + " | ".join(str(c[name]) for c in endings.values()) + " |")


def print_study(patterns: dict[str, Path], pairs: list[tuple[str, str]], starts: Path) -> None:
    """Every table for the actors ``patterns`` names (name: eval-dir pattern with ``{}`` for the object, the
    moving giver's dir that pattern with ``_moving``), those evaluated only: each (earlier, later) of ``pairs``
    episode by episode on total and clean successes per object and then under the moving giver, every static
    actor on the hard starts of ``starts`` (likewise a pattern), and every actor's endings."""

    def evaluated(cells: dict) -> dict:
        return {key: path for key, path in cells.items() if (path / "outcomes.csv").exists()}

    actors = evaluated({(obj, name): Path(str(pattern).format(obj)) for obj in OBJECTS
                        for name, pattern in patterns.items()})  # fmt: skip
    moving = evaluated({(f"{obj} moving", name): Path(f"{pattern}_moving".format(obj)) for obj in OBJECTS
                        for name, pattern in patterns.items()})  # fmt: skip
    cells = {**actors, **moving}
    conditions = list(dict.fromkeys(obj for obj, _ in cells))  # each object, then each under the moving giver
    paired = [(obj, earlier, later, cells[obj, earlier], cells[obj, later]) for obj in conditions
              for earlier, later in pairs if (obj, earlier) in cells and (obj, later) in cells]  # fmt: skip
    print_paired(paired)
    print()
    print_paired(paired, clean=True)
    print_by_hardness(actors, {obj: Path(str(starts).format(obj)) for obj in OBJECTS})
    print_endings(cells)
