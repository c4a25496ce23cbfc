# Hydra group `curriculum` (beyond the paper): resets start with the giver poses nearest the centre
# of the box and widen as the policy succeeds. `level` is the fraction of the reset bank drawn
# from, nearest the centre first; it grows by `step` at each log read (one per PPO iteration) where
# at least `min_episodes` episodes ended with a success rate >= `success_threshold`.
# Mirrors handover.task.config.CurriculumConfig; docs/task.md.
name: giver_box
start_level: 0.1
step: 0.1
success_threshold: 0.5
min_episodes: 32
