# Hydra group `object` (TASK.md §7); mirrors handover.sim.config.ObjectConfig. Shape and size
# come from the USD layer assets_usd/objects/cylinder.usda (handover.assets.OBJECTS).
name: cylinder
mass: 0.00025        # [kg] the paper's code: 0.25 g; a realistic 0.1 is too heavy for the receiver hand (docs/task.md)
friction: 2.0        # Coulomb, object-hand contacts take the larger of the two (hands: 1.0); docs/deviations.md
grasp_offset: -0.175 # grasp frame on the long axis from the centre [m] (TASK.md §4)
axial_symmetry: 0    # every turn about the long axis maps it onto itself (task.symmetric_grasp)
# The giver's grasp on this object, a rest state of the simulation calibrated by
# `python -m handover.sim.grasp NAME` (last round's drift 4.5e-05 m): targets and settled angles [rad],
# and the object pose in the giver palm frame.
giver_hand_target: {ffj0: -0.001, ffj1: 1.657, ffj2: 1.501, ffj3: 1.583, mfj0: 0.0, mfj1: 1.665, mfj2: 1.418, mfj3: 1.612, rfj0: 0.025, rfj1: 1.611, rfj2: 1.451, rfj3: 1.615, thj0: 1.397, thj1: 0.103, thj2: 1.088, thj3: 1.096}
giver_hand_q: {ffj0: -0.0013, ffj1: 1.6366, ffj2: 1.4992, ffj3: 1.5816, mfj0: 0.0, mfj1: 1.6412, mfj2: 1.4162, mfj3: 1.6107, rfj0: 0.0253, rfj1: 1.6105, rfj2: 1.4493, rfj3: 1.6137, thj0: 1.3962, thj1: 0.1036, thj2: 1.0848, thj3: 1.0944}
pos_in_giver_palm: [0.022, 0.0832, -0.0078]
quat_in_giver_palm: [0.0796, 0.7027, -0.7026, 0.0795]   # (x, y, z, w)
