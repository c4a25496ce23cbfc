# Robot placement and start poses (TASK.md §1, §3); mirrors handover.sim.config.SceneConfig.
# Joint angles [rad], base to flange. Why each value (docs/deviations.md, docs/task.md "Limits found"):
# - receiver base 0.3 m nearer the giver than the paper's (-1.25, 0, 0), 0.15 m to the side (the side
#   of both wrists) and on a 0.25 m pedestal: from there the Gen3 reaches 96 % of the reset bank's
#   grasp poses (33 % from (-1.1, 0, 0)).
# - giver elbow up: elbow down, the UR5e forearm hangs beside the object's lower part, where the
#   receiver's hand and wrist go.
giver_base_pos: [0.0, 0.0, 0.0]
receiver_base_pos: [-0.95, 0.15, 0.25]
# Giver palm at (-0.47, 0.04, 0.66), palm facing -x (towards the receiver), fingers along -y:
# the object centre then sits at (-0.49, 0.09, 0.59) with its long axis vertical.
giver_home_q: [-0.7215, -1.1395, 0.5713, 0.5682, -0.7215, -3.1416]
# Receiver palm at (-0.75, 0.15, 0.55), palm facing +x (the giver), fingers along -y: its hand frame
# is 0.28 m from the nominal grasp frame (`python -m handover.task.placement --start -0.75 0.15 0.55`).
receiver_start_q: [1.6592, -0.8966, 0.9082, -2.2335, -2.5474, 1.3366, 2.2399]
receiver_hand_open_q: {thj0: 0.263}
