# Hydra group `curriculum`: resets draw from the whole giver box from the start (the paper).
# Mirrors handover.task.config.CurriculumConfig.
name: none
start_level: 1.0
step: 0.0
success_threshold: 1.0
min_episodes: 1
