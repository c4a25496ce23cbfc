# @package _global_
# Hydra group `experiment` for `python -m handover.train experiment=four_objects_clean resume=<imitation.pt>`:
# PPO alone from the symmetric-frame four-object imitation (`handover.imitate experiment=four_objects_imitation
# task.grasp_end_inset=0.05 task.symmetric_grasp=true`), paid for clean handovers only: the recipe of the best
# four-object actor so far (docs/training.md, "The four-object recipe"; docs/benchmarks.md, "NVIDIA H200: a penalty
# on the giver slip"). Evaluate its checkpoints with task.grasp_end_inset=0.05 task.symmetric_grasp=true.
defaults:
  - four_objects
  - _self_

save_interval: 20
eval:
  episodes: 1024                    # every checkpoint evaluated while training
warm_start_action_std: 0.02         # the imitation's 0.05 costs the cylinders' sampled rollouts 20 points
critic_warmup_iterations: 20
agent:
  algorithm:
    learning_rate: 1.0e-5           # 1e-4's first update after the warm-up moves the actor by a KL of about 15
    use_clipped_value_loss: false
expert:
  coef: 0.0                         # no scripted expert in the loss
task:
  symmetric_grasp: true             # the grasp frame turned by the object's symmetry (docs/deviations.md)
  success_counts_as_timeout: false  # a success ends the episode: no bootstrap from its own value
reward:
  success_bonus: 3000.0             # a handover outweighs holding on to the time-out
  success_bonus_needs_clean: true   # not paid after a giver slip
  slip_penalty: 1000.0              # and the slip penalised where it happens
