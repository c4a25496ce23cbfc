# Hydra group `object` (TASK.md §7); mirrors handover.sim.config.ObjectConfig. Shape and size
# come from the USD layer assets_usd/objects/prism.usda (handover.assets.OBJECTS).
name: prism
mass: 0.00025        # [kg] the paper's code: 0.25 g; a realistic 0.1 is too heavy for the receiver hand (docs/task.md)
friction: 2.0        # Coulomb, object-hand contacts take the larger of the two (hands: 1.0); docs/deviations.md
grasp_offset: -0.175 # grasp frame on the long axis from the centre [m] (TASK.md §4)
axial_symmetry: 4    # quarter turns about the long axis map it onto itself (task.symmetric_grasp)
# The giver's grasp on this object, a rest state of the simulation calibrated by
# `python -m handover.sim.grasp NAME` (last round's drift 3.2e-05 m): targets and settled angles [rad],
# and the object pose in the giver palm frame.
giver_hand_target: {ffj0: -0.031, ffj1: 1.711, ffj2: 1.422, ffj3: 1.573, mfj0: 0.027, mfj1: 1.295, mfj2: 1.808, mfj3: 1.78, rfj0: 0.003, rfj1: 1.249, rfj2: 1.746, rfj3: 1.719, thj0: 1.37, thj1: 0.123, thj2: 1.072, thj3: 1.084}
giver_hand_q: {ffj0: -0.0315, ffj1: 1.6679, ffj2: 1.4201, ffj3: 1.5711, mfj0: 0.0277, mfj1: 1.2927, mfj2: 1.8007, mfj3: 1.7763, rfj0: 0.003, rfj1: 1.249, rfj2: 1.7431, rfj3: 1.7161, thj0: 1.3702, thj1: 0.1238, thj2: 1.069, thj3: 1.0828}
pos_in_giver_palm: [0.023, 0.0712, -0.05]
quat_in_giver_palm: [-0.0287, 0.602, -0.7971, -0.038]   # (x, y, z, w)
