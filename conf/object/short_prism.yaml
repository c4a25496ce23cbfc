# Hydra group `object` (TASK.md §7); mirrors handover.sim.config.ObjectConfig. Shape and size
# come from the USD layer assets_usd/objects/short_prism.usda (handover.assets.OBJECTS).
name: short_prism
mass: 0.00025        # [kg] the paper's code: 0.25 g; e.g. object.mass=0.1 for a realistic object
friction: 1.0
grasp_offset: -0.175 # grasp frame on the long axis from the centre [m] (TASK.md §4)
# The giver's settled grasp on this object (found by closing the hand on it in simulation,
# docs/assets.md): hand joint angles [rad] and the object pose in the giver palm frame.
giver_hand_target: {}
giver_hand_q: {ffj0: -0.031, ffj1: 1.611, ffj2: 1.322, ffj3: 1.473, mfj0: 0.027, mfj1: 1.195, mfj2: 1.708, mfj3: 1.68, rfj0: 0.003, rfj1: 1.149, rfj2: 1.646, rfj3: 1.619, thj0: 1.37, thj1: 0.023, thj2: 0.972, thj3: 0.984}
pos_in_giver_palm: [0.0279, 0.0725, -0.0437]
quat_in_giver_palm: [0.0048, 0.6227, -0.7824, 0.0016]   # (x, y, z, w)
