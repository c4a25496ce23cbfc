# Hydra group `perturbation` (TASK.md §8): the giver holds its reset pose for the whole episode.
# Mirrors handover.task.config.PerturbationConfig.
name: none
linear_speed: 0.0
angular_speed: 0.0
