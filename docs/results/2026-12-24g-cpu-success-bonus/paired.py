"""The runs' checkpoints on the same 1,024 held-out cylinder episodes as the imitation they started from:
episodes the earlier actor handed over and the later did not ("lost"), the reverse ("won"), and an exact
two-sided McNemar test.

``cd docs/results/2026-12-24g-cpu-success-bonus && python paired.py > paired.md``
"""

import sys
from pathlib import Path

HERE = Path(__file__).parent
FIRST_UPDATE = HERE.parent / "2026-12-24f-cpu-policy-update" / "first_update"
IMITATION = FIRST_UPDATE / "ev_imit_cylinder"
sys.path.insert(0, str(FIRST_UPDATE))
from paired import comparison_cells, handed_over  # noqa: E402  (the twenty-eighth session's paired.py, found first)

PAIRS = (  # (earlier, later): eval dirs
    (IMITATION, HERE / "ev_b300_50_cylinder"),
    (IMITATION, HERE / "ev_b300_100_cylinder"),
    (IMITATION, HERE / "ev_b300_199_cylinder"),
    (IMITATION, HERE / "ev_b3000_100_cylinder"),
    (IMITATION, HERE / "ev_b3000_199_cylinder"),
    (HERE / "ev_b300_100_cylinder", HERE / "ev_b3000_100_cylinder"),
    (HERE / "ev_b300_199_cylinder", HERE / "ev_b3000_199_cylinder"),
    (IMITATION, HERE / "ev_w64_b300_50_cylinder"),
    (HERE / "ev_b300_50_cylinder", HERE / "ev_w64_b300_50_cylinder"),
)


def label(eval_dir: Path) -> str:
    return "the imitation" if eval_dir == IMITATION else eval_dir.name.removeprefix("ev_").removesuffix("_cylinder")


print("| earlier | later | earlier's total success | later's | lost | won | McNemar p |")
print("|---|---|---:|---:|---:|---:|---:|")
for earlier_dir, later_dir in PAIRS:
    cells = comparison_cells(handed_over(earlier_dir), handed_over(later_dir))
    print(f"| {label(earlier_dir)} | {label(later_dir)} | {cells} |")
