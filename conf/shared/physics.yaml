# Physics of every `sim` preset (conf/sim/*.yaml put their device and world count on top through their
# defaults list). Mirrors handover.sim.config.SimConfig; MuJoCo-Warp solver options under `solver`.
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
  njmax: 450      # 300 overflowed in training and 450 still does, at the same rate; it costs 1.6 % (docs/benchmarks.md)
  nconmax: 120
  multiccd: false  # up to 4 contact points per cylinder-box or cylinder-capsule pair instead of 1 (box-box: always)
  print_iteration_limits: false  # MuJoCo-Warp's per-world "iterations limit reached" lines; counted either way
# PD drives [N·m/rad, N·m·s/rad, N·m]: the code's PhysX stiffness and effort; damping retuned for
# MuJoCo-Warp (docs/deviations.md). The receiver's targets are measured angles + increments, so a joint
# moves at about stiffness/damping x increment per second: the code's damping (arm 40, hand 0.1) capped
# the tool at ~0.4 m/s and finger closing at ~0.8 rad/s. The giver arm keeps the code's gains; the giver
# hand only holds and then opens to a fixed pose: damped, it opens without flinging the 0.25 g object.
receiver_arm_drive: {stiffness: 800.0, damping: 10.0, effort: 87.0}
receiver_hand_drive: {stiffness: 3.0, damping: 0.03, effort: 0.5}
giver_arm_drive: {stiffness: 800.0, damping: 40.0, effort: 87.0}
giver_hand_drive: {stiffness: 3.0, damping: 2.0, effort: 0.5}
# Coulomb friction of every shape of each robot (the converted menagerie geoms: 1.0); a contact takes the
# larger of its two shapes' (MuJoCo's rule), so with an object of lower friction these decide each hand's grip.
giver_friction: 1.0
receiver_friction: 1.0
