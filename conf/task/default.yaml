# Hydra group `task`: actions, observations, frames, episode end and resets of the handover env
# (TASK.md §2-§5, §9); mirrors handover.task.config.TaskConfig. What each value means and why it
# was chosen: docs/task.md.
episode_length: 275          # policy steps (3.0 s at 3 x 1/275 s), TASK.md §2
# --- actions (TASK.md §5)
action_gain: 1.0             # actions are clipped to [-1, 1] after this gain (code: effectively 100)
tool_translation_step: 0.02  # [m] per unit action, in the tool frame
tool_rotation_step_deg: 8.5  # [deg] per unit action, Euler XYZ increment in the tool frame
ik_damping: 0.01             # lambda of the one damped-least-squares step
synergy_step: 0.075          # [rad] per unit synergy action, times the per-joint gains below
synergies:                   # a6, a7, a8: per-joint gains; the observation is each group's mean angle
  - {thj0: 0.15, ffj1: 0.375, mfj1: 0.375, rfj1: 0.375}
  - {ffj2: 0.30, mfj2: 0.30, rfj2: 0.30, thj2: 0.225}
  - {ffj3: 0.1875, mfj3: 0.1875, rfj3: 0.1875, thj3: 0.1875}
# Joints the actions never move [rad]. thj1: the code's -0.65 is outside this model's range
# [-0.105, 1.163]; 0.0 keeps the thumb where the open start pose has it (docs/task.md).
hand_fixed_q: {ffj0: 0.0, mfj0: 0.0, rfj0: 0.0, thj1: 0.0}
# --- observations (TASK.md §4)
synergy_obs_rounding: 0.1    # [rad] each joint rounded to this before the group mean (code); 0 = off
critic_obs: false            # add the privileged `critic` group (velocities, contacts, phase, giver)
touch_obs: false             # add the `touch` group: receiver hand joint angles [rad], its contact sensors (beyond the paper)
giver_obs: false             # add the `giver` group: giver palm pose, giver hand touching the object (beyond the paper)
object_obs: false            # add the `object` group: the object's shape (1 cylinder, 0 box), length, width [m] (beyond the paper)
# --- frames (TASK.md §4, §6)
grasp_frame_quat: [0.70710678, 0.0, 0.0, 0.70710678]  # grasp frame in the object frame (x, y, z, w)
hand_frame_offset: [0.031, 0.0, -0.0356]  # [m] back frame -> hand frame, in the tool (palm) frame
grasp_end_inset: null        # [m] set: the grasp frame this far inside each object's lower end face, replacing
                             # object.grasp_offset (0.05: 0.175 m from the centre on the long objects, 0.125 m
                             # on the short ones, where the 0.175 m is the end face; beyond the paper)
symmetric_grasp: false       # true: the grasp frame turned about the long axis by the object's symmetry
                             # (object.axial_symmetry) nearest the hand frame, every step (beyond the paper)
# --- episode end (TASK.md §9)
drop_height: 0.25            # [m] object centre below this: fail
tool_min_height: 0.1         # [m] receiver tool below this: fail
tool_max_speed: 10.0         # [m/s] receiver tool faster than this: fail
object_max_distance: 1.0     # [m] grasp frame farther than this from the target: fail, object lost
                             # (beyond TASK.md; knocked objects were flung tens of metres, docs/task.md)
success_distance: 0.05       # [m] grasp frame to target
giver_release_force: 0.0     # [N] success needs the giver-object contact force <= this
slip_speed: 0.5              # [m/s] the object faster than this in the giver palm frame while the giver touches
                             # it has slipped through its fingers: the evaluation's interpenetration rule
                             # (conf/shared/thresholds.yaml) while training, /episode/slipped_success
slip_window: 0.1             # [s] that speed's window (whole control steps), as thresholds' speed_window
giver_release_speed: 2.0     # [rad/s] giver hand targets open at most this fast after the grasp (.inf: at once,
                             # the code); at once, the 0.25 g object spins out of the receiver's hand
success_counts_as_timeout: false  # the code counted a success as a time-out (value bootstrapped)
# --- reset (TASK.md §3): giver palm pose sampled around its home pose, solved by converged IK
giver_position_range: [0.15, 0.15, 0.15]  # [m] +- per world axis
giver_rotation_range: [0.3, 0.6, 0.3]     # [rad] +- roll, pitch, yaw (extrinsic XYZ, world axes)
bank_size: 4096              # sampled poses solved at start-up; resets draw from the accepted ones
bank_ik_seeds: 2             # LM seeds per pose: the home configuration and noisy copies of it
bank_ik_noise: 0.3           # [rad] std of the noisy seeds
bank_ik_iterations: 30
bank_position_tolerance: 0.001  # [m] residual above this rejects a sample
bank_rotation_tolerance: 0.01   # [rad]
# --- logging
log_interval: null           # steps between host reads of the episode statistics (and the action
                             # check); null = agent.num_steps_per_env if given (one read per PPO
                             # iteration), else 1
