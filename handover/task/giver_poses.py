"""The bank of giver reset poses: palm poses sampled in the TASK.md §3 box, solved by converged IK.

At start-up ``bank_size`` palm poses are drawn uniformly around the giver's home palm pose: position
offsets per world axis, orientation R_xyz(roll, pitch, yaw) R_home with the extrinsic XYZ angles
about the world axes through the palm origin. One batched Levenberg-Marquardt solve
(``newton.ik.IKSolver``, seeds: the home configuration and noisy copies) gives the arm joints; a
sample whose palm misses its target by more than the tolerances (or leaves the joint limits) is
rejected. Resets then draw accepted entries on the device.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import newton
import newton.ik
import numpy as np
import warp as wp
from scipy.spatial.transform import Rotation

from handover.assets import GIVER, robot_usd_path
from handover.assets.robots import RobotSpec
from handover.sim.scene import HandoverScene
from handover.task.config import TaskConfig

log = logging.getLogger(__name__)


@dataclass
class GiverPoseBank:
    """Accepted reset samples, each array's first dimension the entry (K accepted of ``sampled``)."""

    arm_q: wp.array
    """Giver arm joints [rad], shape (K, 6)."""
    object_q: wp.array
    """Object free-joint coordinates (p [m], q xyzw) with the object in the giver's hand, shape (K, 7)."""
    offset: wp.array
    """Sampled palm offset from home: position [m] (world axes) then roll, pitch, yaw [rad], shape (K, 6)."""
    palm_pose: np.ndarray
    """Reached palm pose (p, q xyzw), world frame, shape (K, 7)."""
    box_distance: np.ndarray
    """Distance of each sample from the box centre in [0, 1]: the RMS of its offsets over the box
    half-widths (an axis of zero width counts 0), shape (K,); orders the giver-box curriculum."""
    home_palm: wp.transform
    """Giver palm pose at ``scene.giver_home_q`` (the centre of the box), world frame."""
    sampled: int
    """Number of poses drawn before rejection."""

    @property
    def rejection_rate(self) -> float:
        return 1.0 - self.arm_q.shape[0] / self.sampled


def robot_model(robot: RobotSpec, base_pos, device) -> newton.Model:
    """One robot alone (arm and hand, nothing else) with its base at ``base_pos``: the model IK solves on."""
    builder = newton.ModelBuilder()
    base = wp.transform(wp.vec3(*base_pos), wp.quat_identity())
    builder.add_usd(str(robot_usd_path(robot.name)), xform=base, load_visual_shapes=False)
    return builder.finalize(device=device)


def _index(labels: list[str], name: str) -> int:
    names = [label.split("/")[-1] for label in labels]
    return names.index(name)


def arm_coords(model: newton.Model, robot: RobotSpec) -> np.ndarray:
    """Joint coordinate indices of the robot's arm joints in ``model``, base to flange."""
    q_start = model.joint_q_start.numpy()
    return np.array([q_start[_index(model.joint_label, n)] for n in robot.arm_joints])


def body_poses(model: newton.Model, robot: RobotSpec, arm_q) -> dict[str, np.ndarray]:
    """World pose (p, q xyzw) of every body of ``model`` by name, the arm at ``arm_q`` (one forward-kinematics pass)."""
    q = model.joint_q.numpy().copy()
    q[arm_coords(model, robot)] = arm_q
    state = model.state()
    newton.eval_fk(model, wp.array(q, dtype=wp.float32, device=model.device), model.joint_qd, state)
    return {label.split("/")[-1]: pose for label, pose in zip(model.body_label, state.body_q.numpy(), strict=True)}


def solve_palm_ik(
    model: newton.Model,
    robot: RobotSpec,
    seed_q,
    target_p: np.ndarray,
    target_r: Rotation,
    *,
    seeds: int,
    noise: float,
    iterations: int,
    rng_seed: int,
    position_tolerance: float,
    rotation_tolerance: float,
) -> tuple[np.ndarray, ...]:
    """Batched IK of the palm to K target poses (``newton.ik.IKSolver``: Levenberg-Marquardt, analytic Jacobian,
    position + rotation + joint-limit objectives; seeds: ``seed_q`` and noisy copies).

    Returns the arm joints (K, dof), the reached palm poses (K, 7) and whether each solution converged (K,):
    within ``position_tolerance`` [m] and ``rotation_tolerance`` [rad] of its target and within the joint limits.
    """  # fmt: skip
    palm = _index(model.body_label, "palm")
    arm = arm_coords(model, robot)
    start = model.joint_q.numpy().copy()
    start[arm] = seed_q
    k, dev = len(target_p), model.device
    objectives = [
        newton.ik.IKObjectivePosition(link_index=palm, link_offset=wp.vec3(0.0, 0.0, 0.0),
                                      target_positions=wp.array(target_p, dtype=wp.vec3, device=dev)),
        newton.ik.IKObjectiveRotation(link_index=palm, link_offset_rotation=wp.quat_identity(),
                                      target_rotations=wp.array(target_r.as_quat(), dtype=wp.vec4, device=dev)),
        newton.ik.IKObjectiveJointLimit(joint_limit_lower=model.joint_limit_lower,
                                        joint_limit_upper=model.joint_limit_upper),
    ]  # fmt: skip
    solver = newton.ik.IKSolver(
        model, k, objectives, optimizer="lm", jacobian_mode="analytic", sampler="gauss" if seeds > 1 else "none",
        n_seeds=seeds, noise_std=noise, rng_seed=rng_seed,
    )  # fmt: skip
    q_in = wp.array(np.tile(start, (k, 1)), dtype=wp.float32, device=dev)
    q_out = wp.zeros_like(q_in)
    solver.step(q_in, q_out, iterations=iterations)
    # The solver's last forward pass covers every seed; pick each problem's selected seed.
    rows = np.arange(k) * seeds + solver.best_indices.numpy()
    reached = solver.body_q.numpy()[rows, palm]
    q = q_out.numpy()[:, arm]
    lower, upper = model.joint_limit_lower.numpy()[arm], model.joint_limit_upper.numpy()[arm]
    position_error = np.linalg.norm(reached[:, :3] - target_p, axis=1)
    rotation_error = (Rotation.from_quat(reached[:, 3:]) * target_r.inv()).magnitude()
    converged = (position_error <= position_tolerance) & (rotation_error <= rotation_tolerance)
    return q, reached, converged & np.all((q >= lower) & (q <= upper), axis=1)


def build_giver_pose_bank(scene: HandoverScene, task: TaskConfig, seed: int) -> GiverPoseBank:
    """Sample ``task.bank_size`` giver palm poses, solve them and keep those within tolerance.

    Raises:
        RuntimeError: if no sample is accepted.
    """
    model = robot_model(GIVER, scene.scene_cfg.giver_base_pos, scene.device)
    home_palm = body_poses(model, GIVER, scene.scene_cfg.giver_home_q)["palm"]

    k = task.bank_size
    rng = np.random.default_rng(seed)
    half_widths = np.array([*task.giver_position_range, *task.giver_rotation_range])
    unit_offset = rng.uniform(-1.0, 1.0, (k, 6))
    offset = unit_offset * half_widths
    target_p = home_palm[:3] + offset[:, :3]
    target_r = Rotation.from_euler("xyz", offset[:, 3:]) * Rotation.from_quat(home_palm[3:])
    q, reached, accept = solve_palm_ik(model, GIVER, scene.scene_cfg.giver_home_q, target_p, target_r,
                                       seeds=task.bank_ik_seeds, noise=task.bank_ik_noise,
                                       iterations=task.bank_ik_iterations, rng_seed=seed,
                                       position_tolerance=task.bank_position_tolerance,
                                       rotation_tolerance=task.bank_rotation_tolerance)  # fmt: skip
    if not accept.any():
        raise RuntimeError(f"no giver reset pose of {k} converged; check the reset box and giver_home_q")

    obj = scene.object_cfg
    palm_r = Rotation.from_quat(reached[accept, 3:])
    object_q = np.concatenate([reached[accept, :3] + palm_r.apply(obj.pos_in_giver_palm),
                               (palm_r * Rotation.from_quat(obj.quat_in_giver_palm)).as_quat()], axis=1)  # fmt: skip
    bank = GiverPoseBank(
        arm_q=wp.array(q[accept].astype(np.float32), device=scene.device),
        object_q=wp.array(object_q.astype(np.float32), device=scene.device),
        offset=wp.array(offset[accept].astype(np.float32), device=scene.device),
        palm_pose=reached[accept],
        box_distance=np.sqrt(np.mean((unit_offset[accept] * (half_widths > 0)) ** 2, axis=1)),
        home_palm=wp.transform(*home_palm),
        sampled=k,
    )
    log.info("giver reset bank: %d of %d poses accepted (rejection rate %.1f %%)", accept.sum(), k,
             100 * bank.rejection_rate)  # fmt: skip
    return bank
