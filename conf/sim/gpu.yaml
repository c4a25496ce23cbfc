# One CUDA device, the whole control step captured as one CUDA graph.
# Mirrors handover.sim.config.SimConfig; the physics (dt, solver, drives) is conf/shared/physics.yaml.
defaults:
  - /shared/physics@_here_
  - _self_
device: cuda
num_envs: 4096
