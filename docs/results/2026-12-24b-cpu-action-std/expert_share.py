"""The expert term's share of the recipe's actor loss, from the nineteenth session's run A (seed 2):
``python docs/results/2026-12-24b-cpu-action-std/expert_share.py`` from the repository root → expert_share.txt."""

import numpy as np

from handover.logging import read_metrics

base = "docs/results/2026-12-23-h100-eval-while-training"
print("seed 2 of the per-object recipe (run A of", base + "), every 10th iteration")
print("iteration  surrogate  expert NLL  expert weight  weight x NLL  action std  learning rate")
for seg in ("seg1", "seg2", "seg3"):
    m = read_metrics(f"{base}/{seg}/ppo_a")
    loss = m["Loss"]
    it, surrogate, nll = (np.asarray(loss[key]) for key in ("iteration", "surrogate", "expert"))
    weight = np.asarray(m["Expert"]["weight"])
    std, rate = np.asarray(m["Model"]["mean_policy_std"]), np.asarray(m["Optimizer"]["learning_rate"])
    for i in range(len(it)):
        if it[i] % 10 == 0 or i == len(it) - 1:
            print(f"{it[i]:9d}  {surrogate[i]:9.4f}  {nll[i]:10.2f}  {weight[i]:13.5f}  {weight[i] * nll[i]:12.3f}"
                  f"  {std[i]:10.4f}  {rate[i]:.2e}")
    print(f"# {seg}: surrogate > 0 in {(surrogate[it >= 10] > 0).mean():.0%} of its iterations from 10 on")
