# Hydra group `scripted`: the hand-written receiver (handover.scripted.ScriptedReceiver, which says what
# each value is for; docs/task.md "The scripted receiver"). Used by `python -m handover.scripted`,
# `handover.imitate` (the expert) and `handover.evaluate policy=scripted`, e.g. scripted.carry_speed=0.3.
pre_grasp_distance: 0.08   # [m] behind the grasp frame along its x (the palm normal): the approach's far end
grasp_standoff: 0.01       # [m] short of the grasp frame along its x: where the hand frame closes
grasp_shift: 0.0           # [m] along the object axis towards its centre, from the grasp frame: where the hand closes
finger_shift: 0.0          # [m] along the fingers (hand frame z) from the hand frame: where the object sits as the hand closes
position_tolerance: 0.01   # [m] offset from the grasp frame's x axis that counts as aligned
rotation_tolerance: 0.1    # [rad] hand to grasp frame angle that counts as aligned
funnel_width: 3.0          # misalignment (in tolerances beyond one) over which the goal slides back to pre-grasp
close_tolerance: 0.006     # [m] hand frame this near its grasp point, aligned: close, arm still
closing_flexion: 1.1       # [rad] first synergy past this: closing has begun (the preshape stops at 1.0)
closed_flexion: 1.4        # [rad] first synergy at this: closed on the object
settled_flexion: 1.45      # [rad] second synergy at this, the first closed: carry (1.20 drops the cylinders less, pulls the prism through the giver)
gain: 0.8                  # fraction of the remaining pose error commanded per step
carry_speed: 0.2           # action limit while carrying (0.37 m/s along an axis)
preshape: [1.0, 0.8, 0.8]  # [rad] synergy means the fingers curl to while approaching
by_object: {}              # per object preset, values above replaced in its worlds: +scripted.by_object.cylinder.settled_flexion=1.2
