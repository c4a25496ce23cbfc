# python -m handover.tables runs=[<run dir>,...] [episodes=100] [objects=[...]] [perturbations=[...]]
# Evaluates every run (its latest checkpoint, with the sim, scene, task, agent and reward groups of its
# own resolved config) on every object and perturbation, and writes the paper's Tables I-III
# (tables.md, tables.json) beside the paper's numbers into the Hydra run dir. docs/evaluation.md.
# python -m handover.tables merge=[<tables dir>,...] joins earlier calls' tables.json instead (no evaluation).
defaults:
  - evaluate     # episodes, max_worlds, seed, thresholds, sim.device, ... (policy: the runs' checkpoints)
  - _self_

runs: ???        # training run dirs; grouped by reward.distance of their config
merge: []        # tables dirs of earlier calls to join (then runs is not needed)
objects: [prism, short_prism, cylinder, short_cylinder]
perturbations: [none, moving_giver]
