# python -m handover.train: PPO (RSL-RL) on the handover task. Groups and keys: docs/training.md.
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
  - scripted: default          # the expert of expert.coef
  - shared/thresholds@eval.thresholds
  - _self_
  - experiment: null            # a named recipe over all of the above (conf/experiment/)

seed: 0
num_envs: ${agent.num_envs}             # worlds (per object); null = the sim preset's (sim.num_envs)
objects: []           # conf/object presets trained together, one env of num_envs worlds each, by one policy
                      # (e.g. [prism,cylinder]; handover/task/multi_object.py); empty: the `object` group alone
max_iterations: ${agent.max_iterations} # learning iterations of the whole run, resumed ones included
time_budget_s: null   # wall-clock budget [s]; the run stops after the iteration that exceeds it
resume: null          # null | a run dir (its latest model_<it>.pt) | a checkpoint file
save_interval: 100    # checkpoint every this many iterations, and after the last one
eval:                 # held-out evaluation of every checkpoint written (docs/training.md, "Evaluation while training")
  episodes: 0         # episodes per object, the actor's mean acting, as handover.evaluate runs them; 0: none
  max_worlds: 1024    # worlds per object: min(episodes, max_worlds)
  seed: 1000          # the episodes' seed (handover.evaluate's): the same held-out episodes at every checkpoint
critic_warmup_iterations: 0  # the run's first iterations in which only the critic learns (for resume=<imitation.pt>)
expert:               # the scripted receiver beside PPO (handover/runner/expert_ppo.py, docs/training.md)
  coef: 0.0           # weight of its actions' negative log-likelihood under the actor, added to PPO's loss; 0: plain PPO
  decay: 1.0          # the weight's factor per iteration (DAPG's lambda_1), in (0, 1]
fixed_actor_normalizer: false  # true: the actor's observation normaliser keeps the statistics it starts with (a warm start's)
warm_start_action_std: null    # the action std PPO starts with from a warm start (resume=<imitation.pt>); null: the one
                               # saved with it (handover.imitate's init_std). A resumed run keeps the std it has learnt.
device: null          # torch device of the policy; null = the env's device
git_diff: true        # store the uncommitted changes of the checkout and of RSL-RL's repo, if it has one (git/<repo>.diff,
                      # attached to metrics.mcap); false: none (a copy whose git history is not the code's: docs/results/go.sh)
env_factory: handover.task:make_env   # "module:function" that builds the VecEnv from this config
