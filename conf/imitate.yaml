# python -m handover.imitate [rounds=4] [steps_per_round=550] [num_envs=...]: DAgger from the scripted
# receiver, a warm start for PPO (handover/imitate.py, docs/training.md). Writes imitation.pt/.json.
defaults:
  - sim: gpu
  - scene: default
  - object: prism
  - reward: dq
  - perturbation: none
  - obs_noise: none
  - curriculum: none
  - task: default
  - agent: default
  - _self_

seed: 0
num_envs: null          # worlds; null = the sim preset's (sim.num_envs)
rounds: 4               # round 0: the scripted receiver acts; later rounds: the actor fitted so far
steps_per_round: 550    # policy steps per world and round (two 275-step episodes)
fit_steps: 2000         # Adam steps on random mini-batches of all samples so far, after each round, per model
mini_batch_size: 4096
learning_rate: 1.0e-3   # Adam, for the fits only (PPO starts with a fresh optimiser)
device: null            # torch device of the policy; null = the env's device
agent:
  actor:
    distribution_cfg:
      init_std: 0.3     # the noise the later rounds act with and PPO starts from: the paper agent's 1.0
                        # would drown the imitated actions (a full action moves the tool 2 cm per step)
