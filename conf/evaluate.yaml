# python -m handover.evaluate checkpoint=<run dir or model_<it>.pt> [object=...] [perturbation=...] [episodes=100]
# or policy=scripted (the hand-written receiver of handover.scripted). Outcomes: docs/evaluation.md.
# The env and agent groups must be those the checkpoint was trained with (critic_obs, network sizes).
defaults:
  - sim: gpu
  - scene: default
  - object: prism
  - reward: dq
  - perturbation: none
  - obs_noise: none
  - task: default
  - agent: default
  - scripted: default
  - shared/thresholds@thresholds  # anomalies of a §9 success (TASK.md §10)
  - _self_

seed: 1000            # a seed no run trains with: the giver pose bank (drawn from the seed) is held out
policy: checkpoint    # checkpoint | scripted
checkpoint: null      # a run dir (its latest model_<it>.pt) or a checkpoint file; policy=checkpoint only
actions: mean         # mean | sampled: the actor's mean, or drawn from its Gaussian as in training; checkpoint only
episodes: 100         # evaluated episodes in all; spread evenly over the worlds (each world's first k)
max_worlds: 1024      # num_envs = min(episodes, max_worlds)
record: 0             # worlds 0..record-1 are recorded as a USD animation (recording/recording.usdc)
device: null          # torch device of the policy; null = the env's device
