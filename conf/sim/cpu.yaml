# Warp CPU device: tests, debugging, the training fallback without a GPU.
# Mirrors handover.sim.config.SimConfig; the physics (dt, solver, drives) is conf/shared/physics.yaml.
defaults:
  - /shared/physics@_here_
  - _self_
device: cpu
num_envs: 4
