# Hydra group `object` (TASK.md §7); mirrors handover.sim.config.ObjectConfig. Shape and size
# come from the USD layer assets_usd/objects/cylinder.usda (handover.assets.OBJECTS).
name: cylinder
mass: 0.00025        # [kg] the paper's code: 0.25 g; e.g. object.mass=0.1 for a realistic object
friction: 1.0
grasp_offset: -0.175 # grasp frame on the long axis from the centre [m] (TASK.md §4)
# The giver's settled grasp on this object (found by closing the hand on it in simulation,
# docs/assets.md): hand joint angles [rad] and the object pose in the giver palm frame.
giver_hand_target: {}
giver_hand_q: {ffj0: -0.001, ffj1: 1.557, ffj2: 1.401, ffj3: 1.483, mfj0: 0.0, mfj1: 1.565, mfj2: 1.318, mfj3: 1.512, rfj0: 0.025, rfj1: 1.511, rfj2: 1.351, rfj3: 1.515, thj0: 1.397, thj1: 0.003, thj2: 0.988, thj3: 0.996}
pos_in_giver_palm: [0.0257, 0.0819, -0.011]
quat_in_giver_palm: [0.0022, 0.7084, -0.7058, 0.0015]   # (x, y, z, w)
