# PPO as in the paper (TASK.md §11): the code's Stable-Baselines3 settings mapped to RSL-RL 6.1.0.
# Everything but num_envs and max_iterations is RSL-RL's OnPolicyRunner config (train_cfg).
num_envs: 1024
max_iterations: 36621          # 6e8 env steps / (1024 envs * 16 steps)
num_steps_per_env: 16
obs_groups: {actor: [policy], critic: [policy]}   # SB3 feeds the same observation to both
algorithm:
  class_name: PPO
  num_learning_epochs: 20
  num_mini_batches: 4
  learning_rate: 1.0e-4
  schedule: fixed
  desired_kl: null
  gamma: 0.99
  lam: 0.95
  clip_param: 0.2
  entropy_coef: 0.01
  value_loss_coef: 1.0
  use_clipped_value_loss: false  # SB3 clip_range_vf=None
  max_grad_norm: 1.0
  normalize_advantage_per_mini_batch: true  # SB3 normalises advantages per mini-batch
actor:
  class_name: MLPModel
  hidden_dims: [256, 128, 64]
  activation: tanh
  obs_normalization: false
  distribution_cfg: {class_name: GaussianDistribution, init_std: 1.0, std_type: log}  # SB3 log_std_init=0
critic:
  class_name: MLPModel
  hidden_dims: [256, 128, 64]
  activation: tanh
  obs_normalization: false
