# Hydra group `obs_noise`: exact policy observations (the paper). Mirrors
# handover.task.config.ObservationNoiseConfig.
name: none
tool_position: 0.0    # [m] std per axis
tool_rotation: 0.0    # [rad] std per rotation-vector component
object_position: 0.0  # [m] grasp frame
object_rotation: 0.0  # [rad] grasp frame
synergy: 0.0          # [rad] each synergy mean
