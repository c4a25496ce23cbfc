# Hydra group `curriculum` (beyond the paper): resets start with the giver poses nearest the centre
# of the box and widen as the policy succeeds. `level` is the fraction of the reset bank drawn
# from, nearest the centre first; each time `min_episodes` more episodes have ended (over as many
# log reads, one per PPO iteration, as that takes) it grows by `step` if their success rate is
# >= `success_threshold`.
# Mirrors handover.task.config.CurriculumConfig; docs/task.md.
name: giver_box
start_level: 0.1
step: 0.1
success_threshold: 0.5
min_episodes: 32
