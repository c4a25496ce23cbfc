"""Where the eight PPO actors of the slip-penalty recipe fail on the prism, with the cylinder beside it: the four
uniform-start seeds and the four failure-weighted-start seeds at their last checkpoints, on the same 1,024 held-out
episodes per object (CPU, deterministic; their committed ``outcomes.csv``). How many of the eight fail each episode,
where those episodes start in the giver box, and each actor's failures by ending.

``cd docs/results/2026-12-25g-cpu-prism-failures && python by_start.py > by_start.md``
"""

import sys
from collections import Counter
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent.parent
sys.path.insert(0, str(RESULTS / "2026-12-24i-h200-bonus-seeds" / "cpu_eval"))
from compare import read_rows  # noqa: E402

ACTORS = {  # name: eval-dir pattern
    "uniform, seed 0 (24m's B, it. 292)": RESULTS / "2026-12-24m-h200-slip-penalty/cpu_eval/ev_b292_{}",
    "uniform, seed 1 (25a's B, it. 261)": RESULTS / "2026-12-25a-h100-touch-ppo/cpu_eval/ev_b261_{}",
    "uniform, seed 2 (25c's A, it. 281)": RESULTS / "2026-12-25c-h200-recipe-seeds/cpu_eval/ev_a281_{}",
    "uniform, seed 3 (25c's B, it. 281)": RESULTS / "2026-12-25c-h200-recipe-seeds/cpu_eval/ev_b281_{}",
    "fw, seed 0 (25e's A, it. 261)": RESULTS / "2026-12-25e-h100-fw-recipe/cpu_eval/ev_a261_{}",
    "fw, seed 1 (25e's B, it. 261)": RESULTS / "2026-12-25e-h100-fw-recipe/cpu_eval/ev_b261_{}",
    "fw, seed 2 (25f's A, it. 260)": RESULTS / "2026-12-25f-h100-fw-recipe-seeds/cpu_eval/ev_a260_{}",
    "fw, seed 3 (25f's B, it. 260)": RESULTS / "2026-12-25f-h100-fw-recipe-seeds/cpu_eval/ev_b260_{}",
}
START = ("dx", "dy", "dz", "roll", "pitch", "yaw")
"""The giver's offset from the box centre [m, rad], as ``outcomes.csv`` records it."""
QUINTILES = 5


def print_object(obj: str) -> None:
    rows = {name: read_rows(Path(str(pattern).format(obj))) for name, pattern in ACTORS.items()}
    first = next(iter(rows.values()))
    episodes = sorted(first)
    assert all(sorted(r) == episodes for r in rows.values()), "the actors' episodes differ"
    failed = np.array([[r[e]["outcome"] == "fail" for e in episodes] for r in rows.values()])  # actor, episode
    start = np.array([[float(first[e][c]) for c in START] for e in episodes])
    failed_by = failed.sum(axis=0)

    print(f"## {obj}\n\nEpisodes by how many of the eight actors fail them:\n")
    counts = Counter(failed_by.tolist())
    print("| actors failing | " + " | ".join(str(k) for k in range(len(ACTORS) + 1)) + " |")
    print("|---|" + "---:|" * (len(ACTORS) + 1))
    print("| episodes | " + " | ".join(str(counts.get(k, 0)) for k in range(len(ACTORS) + 1)) + " |\n")

    print("The eight actors' mean failure rate [%] by quintile of each start coordinate (lowest first):\n")
    print("| coordinate | " + " | ".join(f"q{q + 1}" for q in range(QUINTILES)) + " | quintile edges |")
    print("|---|" + "---:|" * QUINTILES + "---|")
    for c, name in enumerate(START):
        edges = np.quantile(start[:, c], np.linspace(0, 1, QUINTILES + 1))
        bins = np.clip(np.searchsorted(edges, start[:, c], side="right") - 1, 0, QUINTILES - 1)
        rates = [f"{100 * failed[:, bins == q].mean():.1f}" for q in range(QUINTILES)]
        print(f"| {name} | " + " | ".join(rates) + " | " + ", ".join(f"{x:.2f}" for x in edges) + " |")

    print("\nFailures by ending:\n")
    endings = sorted({r[e]["ending"] for r in rows.values() for e in episodes if r[e]["outcome"] == "fail"})
    print("| actor | failures | " + " | ".join(endings) + " |")
    print("|---|---:|" + "---:|" * len(endings))
    for (name, r), f in zip(rows.items(), failed, strict=True):
        by_ending = Counter(r[e]["ending"] for e, is_failed in zip(episodes, f, strict=True) if is_failed)
        print(f"| {name} | {f.sum()} | " + " | ".join(str(by_ending.get(x, 0)) for x in endings) + " |")
    print()


for obj in ("prism", "cylinder"):
    print_object(obj)
