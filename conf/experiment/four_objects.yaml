# @package _global_
# Hydra group `experiment` for `python -m handover.train experiment=four_objects resume=<imitation.pt>`: PPO
# beside the scripted expert from the four-object imitation (four_objects_imitation), the recipe of the best
# four-object actor (docs/training.md, "The four-object recipe"; docs/benchmarks.md, "NVIDIA H200: a settled
# flexion for each object"). Evaluate its checkpoints with task.grasp_end_inset=0.05 (below).
defaults:
  - four_objects_imitation
  - _self_

num_envs: 2048                      # per object: 8,192 worlds in all
save_interval: 25
critic_warmup_iterations: 10        # the imitation's critic first learns PPO's returns
fixed_actor_normalizer: true        # the actor keeps the observation statistics it was imitated with
agent:
  algorithm:
    learning_rate: 1.0e-4
expert:
  coef: 0.1
  decay: 0.98
task:
  grasp_end_inset: 0.05             # the grasp frame 5 cm inside each object's end (docs/deviations.md)
  success_counts_as_timeout: true   # a success bootstraps from its own value: docs/training.md
reward:
  manipulation_needs_hold: true
