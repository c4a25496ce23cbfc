"""The cylinder's held-out episodes (1,024, static giver, deterministic CPU evaluation): each actor against the
imitation episode by episode, then by where the giver started (total success per fifth of each offset's range in
the TASK.md §3 box), then the episodes every learned actor failed and how they ended under the imitation.

``cd docs/results/2026-12-24i-h200-bonus-seeds/cpu_eval && python by_start.py > by_start.md``
"""

from collections import Counter
from pathlib import Path

import numpy as np
from compare import RESULTS, comparison_cells, handed_over, read_rows

HERE = Path(__file__).parent

ACTORS = {  # name: outcomes.csv (every one of the same 1,024 episodes)
    "scripted": HERE / "ev_scripted_cylinder",
    "imitation": HERE / "ev_imit_cylinder",
    "seed 0, it 239": RESULTS / "2026-12-24h-h200-success-bonus/cpu_eval/ev_b3000_239_cylinder",
    "seed 0, it 461": HERE / "ev_a461_cylinder",
    "seed 1, it 221": HERE / "ev_s1b221_cylinder",
}
LEARNED = [name for name in ACTORS if name != "scripted"]
HALF_WIDTHS = {"dx": 0.15, "dy": 0.15, "dz": 0.15, "roll": 0.3, "pitch": 0.6, "yaw": 0.3}  # TaskConfig defaults
BINS = 5


rows = {name: read_rows(path) for name, path in ACTORS.items()}
episodes = sorted(rows["imitation"])
for name, actor_rows in rows.items():
    assert sorted(actor_rows) == episodes, f"{name}: not the imitation's episodes"
starts = np.array([[float(rows["imitation"][e][c]) for c in HALF_WIDTHS] for e in episodes])
for name, actor_rows in rows.items():  # the evaluations that recorded the starts agree on them
    if "dx" in actor_rows[episodes[0]]:
        theirs = np.array([[float(actor_rows[e][c]) for c in HALF_WIDTHS] for e in episodes])
        assert np.allclose(theirs, starts, atol=2e-4), f"{name}: other giver starts"
by_episode = {name: handed_over(path) for name, path in ACTORS.items()}
print("## Against the imitation, episode by episode (total success; lost, won: episodes only one handed over)\n")
print("| actor | the imitation | the actor | lost | won | McNemar p |")
print("|---|---:|---:|---:|---:|---:|")
for name in ACTORS:
    if name != "imitation":
        print(f"| {name} | {comparison_cells(by_episode['imitation'], by_episode[name])} |")
handed = {name: np.array([by_episode[name][e] for e in episodes]) for name in ACTORS}

print("\n## Total success % by the giver's start (equal fifths of each offset's box; episodes in brackets)\n")
print("| offset | fifth | episodes | " + " | ".join(ACTORS) + " |")
print("|---|---|---:|" + "---:|" * len(ACTORS))
for column, (name, half) in enumerate(HALF_WIDTHS.items()):
    edges = np.linspace(-half, half, BINS + 1)
    fifth = np.clip(np.digitize(starts[:, column], edges[1:-1]), 0, BINS - 1)
    for k in range(BINS):
        chosen = fifth == k
        cells = " | ".join(f"{100 * handed[a][chosen].mean():.1f}" for a in ACTORS)
        print(f"| {name} | {edges[k]:+.2f} to {edges[k + 1]:+.2f} | {chosen.sum()} | {cells} |")

always = np.logical_and.reduce([~handed[a] for a in LEARNED])
independent = np.prod([(~handed[a]).mean() for a in LEARNED]) * len(episodes)
print(f"\n## Episodes every learned actor failed ({', '.join(LEARNED)})\n")
print(f"{always.sum()} of {len(episodes)} (independent failures at these rates would give {independent:.1f});")
print(f"the scripted receiver handed {handed['scripted'][always].sum()} of them over.\n")
endings = Counter(rows["imitation"][e]["ending"] for e, a in zip(episodes, always, strict=True) if a)
all_endings = Counter(rows["imitation"][e]["ending"] for e in episodes if rows["imitation"][e]["outcome"] == "fail")
print("| the imitation's ending | in these | in all its fails |")
print("|---|---:|---:|")
for ending, count in all_endings.most_common():
    print(f"| {ending} | {endings[ending]} | {count} |")
print("\n| offset | mean in these | mean in all | std in all |")
print("|---|---:|---:|---:|")
for column, name in enumerate(HALF_WIDTHS):
    print(f"| {name} | {starts[always, column].mean():+.3f} | {starts[:, column].mean():+.3f} | "
          f"{starts[:, column].std():.3f} |")  # fmt: skip
