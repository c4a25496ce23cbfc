"""The three critic-only runs' ``Value`` metrics side by side.

``R=docs/results/2026-12-24d-cpu-critic-bootstrap; python $R/value_fit.py > $R/value_fit.md``
"""

from pathlib import Path

import numpy as np

from handover.logging import read_metrics

HERE = Path(__file__).parent
RUNS = {
    "a_clipped": "clipped value loss, success as a time-out (the recipe's)",
    "b_unclipped": "unclipped, success as a time-out",
    "c_unclipped_no_success_timeout": "unclipped, a success ends the episode",
}
LATE = slice(10, None)  # iterations 10-39

print("| run | explained variance, it 0 → 10-39 (median) | mean error 10-39 (median) | return std, it 0 → 39 |"
      " Loss/value 10-39 (median) |")  # fmt: skip
print("|---|---:|---:|---:|---:|")
for run, label in RUNS.items():
    m = read_metrics(HERE / run)
    fit, value_loss = m["Value"], np.asarray(m["Loss"]["value"])
    ev, error, spread = (np.asarray(fit[k]) for k in ("explained_variance", "mean_error", "return_std"))
    print(f"| `{run}` ({label}) | {ev[0]:.2f} → {np.median(ev[LATE]):.2f} | {np.median(error[LATE]):.1f} | "
          f"{spread[0]:.0f} → {spread[-1]:.0f} | {np.median(value_loss[LATE]):,.0f} |")
