# Phased handover reward (TASK.md §6) with the `dq` pose distance; the other constants, and the
# scales of every distance, are conf/shared/reward.yaml. Mirrors handover.kernels.config.RewardConfig.
defaults:
  - /shared/reward@_here_
  - _self_
distance: dq
