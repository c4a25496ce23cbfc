sim:
  dt: 0.0036363636363636364
  substeps: 3
  use_graph: true
  solver:
    solver: newton
    integrator: implicitfast
    cone: elliptic
    impratio: 10.0
    iterations: 20
    ls_iterations: 10
    njmax: 450
    nconmax: 120
    multiccd: false
    print_iteration_limits: false
  receiver_arm_drive:
    stiffness: 800.0
    damping: 10.0
    effort: 87.0
  receiver_hand_drive:
    stiffness: 3.0
    damping: 0.03
    effort: 0.5
  giver_arm_drive:
    stiffness: 800.0
    damping: 40.0
    effort: 87.0
  giver_hand_drive:
    stiffness: 3.0
    damping: 2.0
    effort: 0.5
  giver_friction: 1.0
  receiver_friction: 1.0
  device: cuda
  num_envs: 4096
scene:
  giver_base_pos:
  - 0.0
  - 0.0
  - 0.0
  receiver_base_pos:
  - -0.95
  - 0.15
  - 0.25
  giver_home_q:
  - -0.7215
  - -1.1395
  - 0.5713
  - 0.5682
  - -0.7215
  - -3.1416
  receiver_start_q:
  - 1.6592
  - -0.8966
  - 0.9082
  - -2.2335
  - -2.5474
  - 1.3366
  - 2.2399
  receiver_hand_open_q:
    thj0: 0.263
object:
  name: prism
  mass: 0.00025
  friction: 2.0
  grasp_offset: -0.175
  axial_symmetry: 4
  giver_hand_target:
    ffj0: -0.031
    ffj1: 1.711
    ffj2: 1.422
    ffj3: 1.573
    mfj0: 0.027
    mfj1: 1.295
    mfj2: 1.808
    mfj3: 1.78
    rfj0: 0.003
    rfj1: 1.249
    rfj2: 1.746
    rfj3: 1.719
    thj0: 1.37
    thj1: 0.123
    thj2: 1.072
    thj3: 1.084
  giver_hand_q:
    ffj0: -0.0315
    ffj1: 1.6679
    ffj2: 1.4201
    ffj3: 1.5711
    mfj0: 0.0277
    mfj1: 1.2927
    mfj2: 1.8007
    mfj3: 1.7763
    rfj0: 0.003
    rfj1: 1.249
    rfj2: 1.7431
    rfj3: 1.7161
    thj0: 1.3702
    thj1: 0.1238
    thj2: 1.069
    thj3: 1.0828
  pos_in_giver_palm:
  - 0.023
  - 0.0712
  - -0.05
  quat_in_giver_palm:
  - -0.0287
  - 0.602
  - -0.7971
  - -0.038
reward:
  combine: l2
  euler_range: pi
  psi: 2.1
  mu: 0.32
  beta: 0.32
  k: 2.0
  alpha: 12.0
  grasp_bonus: 150.0
  success_bonus: 3000
  success_bonus_needs_clean: true
  slip_penalty: 1000
  manipulation_needs_hold: true
  not_maneuver_divisor: 3.0
  grasp_threshold: 0.4
  contact_force_threshold: 0.0
  contact_weights:
    proximal: 0.65
    medial: 0.65
    fingertip: 0.4
    thumb: 0.65
    palm: 0.4
    other: 0.15
  distance: dq
perturbation:
  name: none
  linear_speed: 0.0
  angular_speed: 0.0
obs_noise:
  name: none
  tool_position: 0.0
  tool_rotation: 0.0
  object_position: 0.0
  object_rotation: 0.0
  synergy: 0.0
curriculum:
  name: failure_weighted
  start_level: 1.0
  step: 0.0
  success_threshold: 1.0
  min_episodes: 1
  floor: 0.1
  prior_episodes: 1.0
  prior_failure: 0.5
  decay: 0.98
task:
  episode_length: 275
  action_gain: 1.0
  tool_translation_step: 0.02
  tool_rotation_step_deg: 8.5
  ik_damping: 0.01
  synergy_step: 0.075
  synergies:
  - thj0: 0.15
    ffj1: 0.375
    mfj1: 0.375
    rfj1: 0.375
  - ffj2: 0.3
    mfj2: 0.3
    rfj2: 0.3
    thj2: 0.225
  - ffj3: 0.1875
    mfj3: 0.1875
    rfj3: 0.1875
    thj3: 0.1875
  hand_fixed_q:
    ffj0: 0.0
    mfj0: 0.0
    rfj0: 0.0
    thj1: 0.0
  synergy_obs_rounding: 0.1
  critic_obs: false
  touch_obs: false
  giver_obs: false
  object_obs: false
  grasp_frame_quat:
  - 0.70710678
  - 0.0
  - 0.0
  - 0.70710678
  hand_frame_offset:
  - 0.031
  - 0.0
  - -0.0356
  grasp_end_inset: 0.05
  symmetric_grasp: true
  drop_height: 0.25
  tool_min_height: 0.1
  tool_max_speed: 10.0
  object_max_distance: 1.0
  success_distance: 0.05
  giver_release_force: 0.0
  slip_speed: 0.5
  slip_window: 0.1
  giver_release_speed: 2.0
  success_counts_as_timeout: false
  giver_position_range:
  - 0.15
  - 0.15
  - 0.15
  giver_rotation_range:
  - 0.3
  - 0.6
  - 0.3
  bank_size: 4096
  bank_ik_seeds: 2
  bank_ik_noise: 0.3
  bank_ik_iterations: 30
  bank_position_tolerance: 0.001
  bank_rotation_tolerance: 0.01
  log_interval: null
agent:
  num_envs: null
  max_iterations: 6104
  num_steps_per_env: 24
  obs_groups:
    actor:
    - policy
    critic:
    - policy
  algorithm:
    class_name: PPO
    num_learning_epochs: 5
    num_mini_batches: 4
    learning_rate: 1.0e-05
    schedule: adaptive
    desired_kl: 0.01
    gamma: 0.99
    lam: 0.95
    clip_param: 0.2
    entropy_coef: 0.0
    value_loss_coef: 1.0
    use_clipped_value_loss: false
    max_grad_norm: 1.0
  actor:
    class_name: MLPModel
    hidden_dims:
    - 256
    - 128
    - 64
    activation: elu
    obs_normalization: true
    distribution_cfg:
      class_name: GaussianDistribution
      init_std: 1.0
      std_type: scalar
  critic:
    class_name: MLPModel
    hidden_dims:
    - 256
    - 128
    - 64
    activation: elu
    obs_normalization: true
scripted:
  pre_grasp_distance: 0.08
  grasp_standoff: 0.01
  grasp_shift: 0.02
  finger_shift: 0.0
  position_tolerance: 0.01
  rotation_tolerance: 0.1
  funnel_width: 3.0
  close_tolerance: 0.006
  closing_flexion: 1.1
  closed_flexion: 1.4
  settled_flexion: 1.45
  gain: 0.8
  carry_speed: 0.2
  preshape:
  - 1.0
  - 0.8
  - 0.8
  by_object:
    cylinder:
      settled_flexion: 1.2
    short_cylinder:
      settled_flexion: 1.2
eval:
  thresholds:
    interpenetration_speed: 0.5
    snatch_speed: 1.0
    contact_force: 0.0
    speed_window: 0.1
  episodes: 1024
  max_worlds: 1024
  seed: 1000
seed: 0
num_envs: 2048
objects:
- prism
- short_prism
- cylinder
- short_cylinder
max_iterations: 262
time_budget_s: 205
resume: docs/results/2026-12-25d-cpu-failure-weighted-imitation/imit_sym_s0_fw/imitation.pt
save_interval: 90
critic_warmup_iterations: 20
expert:
  coef: 0
  decay: 0.98
fixed_actor_normalizer: true
warm_start_action_std: 0.02
device: null
git_diff: false
env_factory: handover.task:make_env
