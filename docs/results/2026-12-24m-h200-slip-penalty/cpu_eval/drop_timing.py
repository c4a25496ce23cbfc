"""When the cylinders' drops after the grasp happen, against the successes and the time-outs after the grasp: from
an evaluation's per-step ``distances`` channel (``eval.mcap``, too large to keep here; re-run the evaluation of
README.md into a scratch dir: the CPU's episodes are the same) and the endings of the kept ``outcomes.csv``. Per
ending, the medians of the grasp's step, of the steps from it to the episode's end and to the giver hand's last
contact, and of the grasp frame's distance to the target at the end; the share of episodes whose giver hand still
touched the object in the last ``WINDOW`` steps; and the mean count of receiver sensors touching the object at
steps after the grasp and before the end.

``python drop_timing.py OBJECT=SCRATCH_EVAL_DIR:KEPT_EVAL_DIR ... > drop_timing.md``
"""

import csv
import sys
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parents[2]
sys.path.insert(0, str(RESULTS / "2026-12-24l-h100-clean-bonus-ppo" / "cpu_eval"))
from slip_timing import WINDOW, per_step_series  # noqa: E402

from handover.logging import read_tables  # noqa: E402

ENDINGS = ("success", "drop_after_grasp", "timeout_after_grasp", "timeout_giver_touching")
AFTER_GRASP = (0, 10, 20, 30, 40, 60)  # [steps] after the grasp
BEFORE_END = (30, 20, 10, 5, 1)  # [steps] before the episode's last step
COLUMNS = ("giver_object_force", "target_translation", "receiver_contacts")


def endings(outcomes_csv: Path) -> dict[tuple[int, int], str]:
    with outcomes_csv.open() as f:
        return {(int(r["world"]), int(r["episode"])): r["ending"] for r in csv.DictReader(f)}


def by_ending(eval_mcap: Path, ending_of: dict) -> dict[str, dict]:
    tables = read_tables(eval_mcap)
    episodes, series = tables["episodes"], per_step_series(tables["distances"], COLUMNS)
    rows = {e: [] for e in ENDINGS}
    for world, episode, grasp_step in zip(episodes["world"], episodes["episode"], episodes["grasp_step"],
                                          strict=True):  # fmt: skip
        ending = ending_of[world, episode]
        if ending not in rows:
            continue
        force, translation, contacts = series[world, episode].T
        end = len(force) - 1
        rows[ending].append({
            "grasp": grasp_step, "to_end": end - grasp_step,
            "giver_last": np.nonzero(force > 0)[0].max() - grasp_step,
            "giver_at_end": bool((force[-WINDOW:] > 0).any()), "translation_end": translation[-1],
            "after": [contacts[grasp_step + k] if grasp_step + k <= end else np.nan for k in AFTER_GRASP],
            "before": [contacts[end - k] if end - k >= grasp_step else np.nan for k in BEFORE_END],
        })  # fmt: skip
    return {e: r for e, r in rows.items() if r}


def main(cells: list[str]) -> None:
    results = {}
    for obj, dirs in (c.split("=", 1) for c in cells):
        scratch, kept = (Path(d) for d in dirs.split(":"))
        results[obj] = by_ending(scratch / "eval.mcap", endings(kept / "outcomes.csv"))
    print("## Medians per ending [steps, m]; the share with the giver touching in the last "
          f"{WINDOW} steps\n")
    print("| object | ending | episodes | grasp step | grasp to end | grasp to the giver's last contact | "
          "target distance at the end | giver touching at the end |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for obj, by in results.items():
        for ending, rows in by.items():
            med = {k: np.median([r[k] for r in rows]) for k in ("grasp", "to_end", "giver_last", "translation_end")}
            touching = np.mean([r["giver_at_end"] for r in rows])
            print(f"| {obj} | {ending} | {len(rows)} | {med['grasp']:.0f} | {med['to_end']:.0f} | "
                  f"{med['giver_last']:.0f} | {med['translation_end']:.3f} | {touching:.2f} |")
    print("\n## Receiver sensors touching the object (mean count), after the grasp and before the end [steps]\n")
    print("| object | ending | " + " | ".join(f"grasp +{k}" for k in AFTER_GRASP) + " | "
          + " | ".join(f"end -{k}" for k in BEFORE_END) + " |")  # fmt: skip
    print("|---|---|" + "---:|" * (len(AFTER_GRASP) + len(BEFORE_END)))
    for obj, by in results.items():
        for ending, rows in by.items():
            after = np.nanmean([r["after"] for r in rows], axis=0)
            before = np.nanmean([r["before"] for r in rows], axis=0)
            print(f"| {obj} | {ending} | " + " | ".join(f"{v:.1f}" for v in (*after, *before)) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
