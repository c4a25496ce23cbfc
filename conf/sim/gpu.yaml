# One CUDA device, the whole control step captured as one CUDA graph.
# Mirrors handover.sim.config.SimConfig; MuJoCo-Warp solver options under `solver`.
device: cuda
num_envs: 4096
dt: 0.0036363636363636364   # 1/275 s (TASK.md §2)
substeps: 3
use_graph: true
solver:
  solver: newton
  integrator: implicitfast
  cone: elliptic
  impratio: 10.0
  iterations: 20
  ls_iterations: 10
  njmax: 300
  nconmax: 120
# PhysX gains of the paper's code retuned for MuJoCo-Warp (docs/deviations.md).
arm_drive: {stiffness: 800.0, damping: 40.0, effort: 87.0}
hand_drive: {stiffness: 3.0, damping: 0.1, effort: 0.5}
