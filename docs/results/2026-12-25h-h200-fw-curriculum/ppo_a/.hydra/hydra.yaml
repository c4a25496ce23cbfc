hydra:
  run:
    dir: /tmp/runs/ppo_a
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
  launcher:
    _target_: hydra._internal.core_plugins.basic_launcher.BasicLauncher
  sweeper:
    _target_: hydra._internal.core_plugins.basic_sweeper.BasicSweeper
    max_batch_size: null
    params: null
  help:
    app_name: ${hydra.job.name}
    header: '${hydra.help.app_name} is powered by Hydra.

      '
    footer: 'Powered by Hydra (https://hydra.cc)

      Use --hydra-help to view Hydra specific help

      '
    template: '${hydra.help.header}

      == Configuration groups ==

      Compose your configuration from those groups (group=option)


      $APP_CONFIG_GROUPS


      == Config ==

      Override anything in the config (foo.bar=value)


      $CONFIG


      ${hydra.help.footer}

      '
  hydra_help:
    template: 'Hydra (${hydra.runtime.version})

      See https://hydra.cc for more info.


      == Flags ==

      $FLAGS_HELP


      == Configuration groups ==

      Compose your configuration from those groups (For example, append hydra/job_logging=disabled
      to command line)


      $HYDRA_CONFIG_GROUPS


      Use ''--cfg hydra'' to Show the Hydra config.

      '
    hydra_help: ???
  hydra_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][HYDRA] %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
    root:
      level: INFO
      handlers:
      - console
    loggers:
      logging_example:
        level: DEBUG
    disable_existing_loggers: false
  job_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][%(name)s][%(levelname)s] - %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
      file:
        class: logging.FileHandler
        formatter: simple
        filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
    root:
      level: INFO
      handlers:
      - console
      - file
    disable_existing_loggers: false
  env: {}
  mode: RUN
  searchpath: []
  callbacks: {}
  output_subdir: .hydra
  overrides:
    hydra:
    - hydra.run.dir=/tmp/runs/ppo_a
    - hydra.mode=RUN
    task:
    - git_diff=false
    - resume=docs/results/2026-12-25d-cpu-failure-weighted-imitation/imit_sym_s0_fw/imitation.pt
    - fixed_actor_normalizer=true
    - experiment=four_objects
    - num_envs=2048
    - save_interval=90
    - eval.episodes=1024
    - expert.coef=0
    - warm_start_action_std=0.02
    - task.success_counts_as_timeout=false
    - agent.algorithm.use_clipped_value_loss=false
    - agent.algorithm.learning_rate=1e-5
    - critic_warmup_iterations=20
    - reward.success_bonus=3000
    - task.symmetric_grasp=true
    - reward.success_bonus_needs_clean=true
    - reward.slip_penalty=1000
    - curriculum=failure_weighted
    - max_iterations=262
    - seed=0
    - time_budget_s=205
  job:
    name: train
    chdir: null
    override_dirname: agent.algorithm.learning_rate=1e-5,agent.algorithm.use_clipped_value_loss=false,critic_warmup_iterations=20,curriculum=failure_weighted,eval.episodes=1024,experiment=four_objects,expert.coef=0,fixed_actor_normalizer=true,git_diff=false,max_iterations=262,num_envs=2048,resume=docs/results/2026-12-25d-cpu-failure-weighted-imitation/imit_sym_s0_fw/imitation.pt,reward.slip_penalty=1000,reward.success_bonus=3000,reward.success_bonus_needs_clean=true,save_interval=90,seed=0,task.success_counts_as_timeout=false,task.symmetric_grasp=true,time_budget_s=205,warm_start_action_std=0.02
    id: ???
    num: ???
    config_name: train
    env_set: {}
    env_copy: []
    config:
      override_dirname:
        kv_sep: '='
        item_sep: ','
        exclude_keys: []
  runtime:
    version: 1.3.8
    version_base: '1.3'
    cwd: /work/main
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: /work/main/conf
      schema: file
      provider: main
    - path: ''
      schema: structured
      provider: schema
    output_dir: /tmp/runs/ppo_a
    choices:
      experiment: four_objects
      scripted: default
      agent: default
      task: default
      curriculum: failure_weighted
      obs_noise: none
      perturbation: none
      reward: dq
      object: prism
      scene: default
      sim: gpu
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: default
      hydra/hydra_logging: default
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: basic
      hydra/launcher: basic
      hydra/output: default
  verbose: false
