# Hydra group `curriculum` (beyond the paper): resets draw the giver poses the policy fails from more often.
# Each bank entry is drawn in proportion to `floor` plus its failure rate over the episodes that started from it,
# (failures + prior_failure * prior_episodes) / (episodes + prior_episodes); at each log read (one PPO iteration)
# the weights are redrawn, then every count keeps `decay` of itself. The whole box from the start.
# Mirrors handover.task.config.CurriculumConfig; docs/task.md.
name: failure_weighted
start_level: 1.0
step: 0.0
success_threshold: 1.0
min_episodes: 1
floor: 0.1
prior_episodes: 1.0
prior_failure: 0.5
decay: 0.98
