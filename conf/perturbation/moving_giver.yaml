# Hydra group `perturbation` (TASK.md §8): the giver palm moves for the whole episode in a random
# direction per world, reflected at the faces of the reset box, through per-step DLS IK.
# Mirrors handover.task.config.PerturbationConfig.
name: moving_giver
linear_speed: 0.03   # [m/s] (paper)
angular_speed: 0.16  # [rad/s] (paper)
ik_damping: 0.05     # lambda of the giver's per-step DLS IK (the box reaches the edge of the UR5e's workspace)
