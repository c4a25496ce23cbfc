"""The moving giver (TASK.md §8): constant speeds, reflected inside the reset box, tracked by IK."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import warp as wp
from scipy.spatial.transform import Rotation

from ._helpers import env_cfg

LINEAR, ANGULAR = 0.03, 0.16
POSITION_RANGE, ROTATION_RANGE = np.array([0.15, 0.15, 0.15]), np.array([0.3, 0.6, 0.3])


def _turn(q1: np.ndarray, q0: np.ndarray) -> np.ndarray:
    """Rotation angle [rad] from q0 to q1, quaternions (x, y, z, w) of any leading shape."""
    turn = Rotation.from_quat(q1.reshape(-1, 4)) * Rotation.from_quat(q0.reshape(-1, 4)).inv()
    return turn.magnitude().reshape(q1.shape[:-1])


def test_commanded_pose_keeps_speed_and_box(rng):
    from handover.kernels.episode import launch_move_giver_target
    from handover.task.buffers import GiverMotion

    n, dt, steps = 256, 0.05, 400
    motion = GiverMotion.allocate(n, 6, "cpu")
    start = rng.uniform(-1.0, 1.0, (n, 6)) * np.concatenate([POSITION_RANGE, ROTATION_RANGE])
    directions = rng.normal(size=(n, 2, 3))
    directions /= np.linalg.norm(directions, axis=2, keepdims=True)
    motion.offset.assign(start.astype(np.float32))
    velocity = np.concatenate([LINEAR * directions[:, 0], ANGULAR * directions[:, 1]], axis=1)
    motion.velocity.assign(velocity.astype(np.float32))
    nominal = wp.transform(wp.vec3(-0.47, 0.04, 0.66), wp.quat_rpy(0.3, -0.2, 1.0))
    home = Rotation.from_quat(list(nominal.q))
    poses, offsets = [], []
    for _ in range(steps):
        launch_move_giver_target(nominal=nominal, position_range=wp.vec3(*POSITION_RANGE),
                                 rotation_range=wp.vec3(*ROTATION_RANGE), angular_speed=ANGULAR, dt=dt,
                                 giver=motion)  # fmt: skip
        poses.append(motion.target.numpy().astype(np.float64))
        offsets.append(motion.offset.numpy().copy())
    poses, offsets = np.array(poses), np.array(offsets)
    assert (np.abs(offsets[..., :3]) <= POSITION_RANGE + 1e-6).all()
    assert (np.abs(offsets[..., 3:]) <= ROTATION_RANGE + 1e-6).all()
    # The pose is the offset applied to the nominal pose (extrinsic XYZ about world axes).
    euler = (Rotation.from_quat(poses[-1, :, 3:]) * home.inv()).as_euler("xyz")
    np.testing.assert_allclose(euler, offsets[-1, :, 3:], atol=1e-4)
    linear = np.linalg.norm(np.diff(poses[..., :3], axis=0), axis=2) / dt
    angular = _turn(poses[1:, :, 3:], poses[:-1, :, 3:]) / dt
    turned = np.diff(np.sign(np.diff(offsets, axis=0)), axis=0) != 0  # a component turned around
    assert turned[..., :3].any() and turned[..., 3:].any()
    np.testing.assert_allclose(linear, LINEAR, rtol=1e-3)
    np.testing.assert_allclose(angular, ANGULAR, rtol=1e-2)


@pytest.mark.parametrize("steps", [120])
def test_giver_palm_moves_at_the_configured_speeds(steps):
    from handover.task import make_env

    env = make_env(env_cfg(num_envs=4, perturbation="moving_giver"))
    body_q = env.scene.torch_views()["body_q"]
    palm = env.scene.giver.palm_body
    poses = []
    for _ in range(steps):
        _, _, dones, _ = env.step(torch.zeros(env.num_envs, env.num_actions))
        assert not dones.any()
        poses.append(body_q[:, palm].numpy().astype(np.float64))
    poses = np.array(poses)[20:]  # past the start transient of the arm's tracking
    window = 10
    dt = window * env.cfg.sim.control_dt
    linear = np.linalg.norm(poses[window:, :, :3] - poses[:-window, :, :3], axis=2) / dt
    angular = _turn(poses[window:, :, 3:], poses[:-window, :, 3:]) / dt
    # Reflections shorten a window's chord; the median window moves straight.
    np.testing.assert_allclose(np.median(linear, axis=0), LINEAR, rtol=0.1)
    np.testing.assert_allclose(np.median(angular, axis=0), ANGULAR, rtol=0.15)
    home = env.bank.home_palm
    offset_p = poses[..., :3] - np.array(home.p)
    home_r = Rotation.from_quat(list(home.q))
    offset_r = (Rotation.from_quat(poses[..., 3:].reshape(-1, 4)) * home_r.inv()).as_euler("xyz")
    assert (np.abs(offset_p) <= POSITION_RANGE + 0.005).all()
    assert (np.abs(offset_r) <= ROTATION_RANGE + 0.02).all()
