# Constants of the phased handover reward (TASK.md §6) shared by every `reward` preset
# (conf/reward/*.yaml choose the distance on top). Mirrors handover.kernels.config.RewardConfig,
# which validates every field.
combine: l2          # dq only: l2 = ||sigma_diff - I||_2 over 8 components (paper eq. 7); sum = ||P-1|| + ||D|| (code)
euler_range: pi      # euler only: pi = angles in (-pi, pi]; two_pi = wrapped to [0, 2pi) as IsaacLab 1.x (code)
psi: 2.1             # translation scale of euler/matrix [1/m] (code: 1/0.46)
mu: 0.32             # Euler-angle scale [1/rad] (code: 1/3.1)
beta: 0.32           # relative-angle scale of matrix [1/rad] (code: 1/pi)
k: 2.0               # exp(-k d) decay (code: 2; paper eq. 2: 1)
alpha: 12.0          # manipulation weight, alpha exp(-k d_TGT) (paper eq. 6)
grasp_bonus: 150.0   # paid once when the grasp first holds (code)
success_bonus: 300.0 # paid once on success (code)
success_bonus_needs_clean: false  # true: not paid for a success after a slip (task.slip_speed; beyond the paper)
slip_penalty: 0.0    # subtracted once, on the step the object first slips through the giver's fingers (beyond the paper)
manipulation_needs_hold: false  # true: alpha exp(-k d_TGT) only on steps that meet the grasp condition (beyond the paper)
not_maneuver_divisor: 3.0   # approach term divided by this when m_MAN is false (code)
grasp_threshold: 0.4        # grasp: thumb contact and weighted non-thumb contacts strictly > this
contact_force_threshold: 0.0  # sensor in contact when |force| > this [N] (code: > 0)
contact_weights:     # w_c by link class (code)
  proximal: 0.65
  medial: 0.65
  fingertip: 0.4
  thumb: 0.65
  palm: 0.4
  other: 0.15
