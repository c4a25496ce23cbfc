# Fast default: many worlds, short rollouts, few epochs, adaptive learning rate (the usual RSL-RL
# recipe for GPU simulation). Everything but num_envs and max_iterations is RSL-RL's train_cfg.
num_envs: null                 # the sim preset's world count (sim=gpu: 4096)
max_iterations: 6104           # about the paper's 6e8 env steps at 4096 envs * 24 steps
num_steps_per_env: 24
obs_groups: {actor: [policy], critic: [policy]}
algorithm:
  class_name: PPO
  num_learning_epochs: 5
  num_mini_batches: 4
  learning_rate: 1.0e-3
  schedule: adaptive           # scales the learning rate to keep the KL near desired_kl
  desired_kl: 0.01
  gamma: 0.99
  lam: 0.95
  clip_param: 0.2
  entropy_coef: 0.0            # 0.01 let the action std grow to 12 on the GPU (docs/benchmarks.md)
  value_loss_coef: 1.0
  use_clipped_value_loss: true
  max_grad_norm: 1.0
actor:
  class_name: MLPModel
  hidden_dims: [256, 128, 64]
  activation: elu
  obs_normalization: true      # empirical mean/std, saved in the checkpoint
  distribution_cfg: {class_name: GaussianDistribution, init_std: 1.0, std_type: scalar}
critic:
  class_name: MLPModel
  hidden_dims: [256, 128, 64]
  activation: elu
  obs_normalization: true
