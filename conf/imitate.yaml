# python -m handover.imitate [rounds=3] [steps_per_round=550] [num_envs=...]: imitation of the scripted
# receiver (behaviour cloning; DAgger with rounds > 1), a warm start for PPO. Writes imitation.pt and
# imitation.json into the run dir (handover/imitate.py, docs/training.md "Warm start").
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
  - scripted: default
  - _self_
  - experiment: null            # a named recipe over all of the above (conf/experiment/)

seed: 0
num_envs: null          # worlds (per object); null = the sim preset's (sim.num_envs)
objects: []             # conf/object presets imitated together, one env each, by one actor (e.g. [prism,cylinder]);
                        # empty: the `object` group alone
rounds: 3               # round 0: the scripted receiver acts; later rounds (DAgger): the actor fitted so far
                        # acts, the scripted receiver labels. 1 (behaviour cloning): 71 %, 3: 93 % total success
                        # on the prism (docs/benchmarks.md, "DAgger of the stateless scripted receiver")
steps_per_round: 550    # policy steps per world and round (two 275-step episodes)
fit_steps: 2000         # Adam steps on random mini-batches of all samples so far, after each round, per model
mini_batch_size: 4096
learning_rate: 1.0e-3   # Adam, for the fits only (PPO starts with a fresh optimiser)
device: null            # torch device of the policy; null = the env's device
agent:
  actor:
    distribution_cfg:
      init_std: 0.05    # the noise the later rounds act with and PPO starts from: actions are increments of
                        # the tool target (a full one is 2 cm), so noise adds up; with 0.3 the imitation
                        # acting succeeded ~1 % of the time, with 0.05 64 % (docs/benchmarks.md)
