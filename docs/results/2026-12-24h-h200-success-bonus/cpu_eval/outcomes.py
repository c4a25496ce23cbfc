"""Write each evaluation's ``outcomes.csv`` from its ``eval.json`` (not kept: 0.5 MB each): per episode its world,
index, outcome and the object's largest speed in the giver's palm frame while the giver touched it [m/s], the
measurement behind an interpenetration (docs/evaluation.md).

``python outcomes.py EVAL_DIR...``
"""

import csv
import json
import sys
from pathlib import Path

COLUMNS = ("world", "episode", "outcome", "max_speed_in_giver_frame")


def write_outcomes(eval_dir: Path) -> None:
    records = json.loads((eval_dir / "eval.json").read_text())["episode_records"]
    with open(eval_dir / "outcomes.csv", "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(COLUMNS)
        writer.writerows(
            [r["world"], r["episode"], r["outcome"], f"{r['max_speed_in_giver_frame']:.4f}"] for r in records
        )


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        write_outcomes(Path(arg))
