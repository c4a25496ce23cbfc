# Robot placement and start poses (TASK.md §1, §3); mirrors handover.sim.config.SceneConfig.
# Receiver base moved from the paper's (-1.25, 0, 0) to (-1.1, 0, 0) so the whole reset box is in
# reach of the Gen3 (docs/deviations.md). Joint angles [rad], base to flange.
giver_base_pos: [0.0, 0.0, 0.0]
receiver_base_pos: [-1.1, 0.0, 0.0]
# Giver palm at (-0.47, 0.04, 0.66), palm facing -x (towards the receiver), fingers along -y:
# the object centre then sits at (-0.5, 0.0, 0.6) with its long axis vertical.
giver_home_q: [-0.7215, -0.5919, -0.5713, 1.1632, -0.7215, -3.1416]
# Receiver hand frame about 0.41 m from the nominal grasp frame, palm facing +x (the giver).
receiver_start_q: [1.1363, -0.8566, 1.9095, -1.9217, -2.3647, 1.5227, 3.1522]
receiver_hand_open_q: {thj0: 0.263}
