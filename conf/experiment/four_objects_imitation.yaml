# @package _global_
# Hydra group `experiment` for `python -m handover.imitate experiment=four_objects_imitation`: the imitation
# that the best four-object actor starts from (docs/training.md, "The four-object recipe"; it is
# docs/results/2026-12-22b-cpu-per-object/imit_po/, made on the CPU with sim=cpu num_envs=32).
objects: [prism, short_prism, cylinder, short_cylinder]
scripted:
  grasp_shift: 0.02
  by_object:   # the expert carries the cylinders sooner (docs/task.md, "The scripted receiver")
    cylinder: {settled_flexion: 1.20}
    short_cylinder: {settled_flexion: 1.20}
