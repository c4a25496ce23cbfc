# Hydra group `obs_noise` (beyond the paper): Gaussian noise of the size a real set-up would see on
# the policy observations, fresh every step; the critic group stays exact. Joint encoders make the
# tool pose precise; the object pose comes from vision (a few mm, a few degrees).
# Mirrors handover.task.config.ObservationNoiseConfig.
name: sensor
tool_position: 0.002  # [m] std per axis
tool_rotation: 0.01   # [rad] std per rotation-vector component
object_position: 0.005
object_rotation: 0.05
synergy: 0.02         # [rad] each synergy mean
