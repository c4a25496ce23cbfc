"""Write each evaluation's ``outcomes.csv`` from its ``eval.json`` (not kept: 0.7 MB each): per episode its world,
index, outcome, ending (``handover.evaluation.fail_reason``), the object's largest speed in the giver's palm frame
while the giver touched it [m/s], and where the giver started: the palm's offset from the box centre along the world
axes [m] and the extrinsic XYZ angles of its rotation from the centre's (roll, pitch, yaw [rad]; TASK.md §3).

``python outcomes.py HOME_EVAL_DIR EVAL_DIR...``: the box centre is HOME_EVAL_DIR's ``config.giver_home_palm``
(evaluations before it was recorded have none; every evaluation of one seed and giver shares it).
"""

import csv
import json
import sys
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from handover.evaluation import EpisodeRecord, fail_reason

START_COLUMNS = ("dx", "dy", "dz", "roll", "pitch", "yaw")
COLUMNS = ("world", "episode", "outcome", "ending", "max_speed_in_giver_frame", *START_COLUMNS)


def giver_offsets(palm_starts: np.ndarray, home_palm: np.ndarray) -> np.ndarray:
    """(N, 6) offsets of the (N, 7) palm poses from ``home_palm``, in START_COLUMNS order."""
    rotation = Rotation.from_quat(palm_starts[:, 3:]) * Rotation.from_quat(home_palm[3:]).inv()
    return np.concatenate([palm_starts[:, :3] - home_palm[:3], rotation.as_euler("xyz")], axis=1)


def write_outcomes(eval_dir: Path, home_palm: np.ndarray) -> None:
    rows = json.loads((eval_dir / "eval.json").read_text())["episode_records"]
    offsets = giver_offsets(np.asarray([r["giver_palm_start"] for r in rows]), home_palm)
    with open(eval_dir / "outcomes.csv", "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(COLUMNS)
        for row, offset in zip(rows, offsets, strict=True):
            record = EpisodeRecord(**{k: v for k, v in row.items() if k != "outcome"})
            ending = row["outcome"] if row["outcome"] != "fail" else fail_reason(record)
            writer.writerow([row["world"], row["episode"], row["outcome"], ending,
                             f"{row['max_speed_in_giver_frame']:.4f}", *(f"{v:.4f}" for v in offset)])  # fmt: skip


if __name__ == "__main__":
    home_dir, *eval_dirs = map(Path, sys.argv[1:])
    home = np.asarray(json.loads((home_dir / "eval.json").read_text())["config"]["giver_home_palm"])
    for eval_dir in eval_dirs:
        write_outcomes(eval_dir, home)
