"""The robot placement of conf/scene: the receiver reaches the reset bank's grasp poses and its start pose."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from ._helpers import env_cfg


def test_receiver_reaches_the_grasp_poses_and_its_start_pose():
    from handover.assets import RECEIVER
    from handover.task.config import env_config
    from handover.task.giver_poses import body_poses
    from handover.task.placement import ReceiverIK, giver_bank, parser

    env = env_config(env_cfg(num_envs=1, bank_size=128))
    ik = ReceiverIK(env, parser().parse_args([]))
    # Measured (seed 0): 96 % of a 1024-pose bank, 33 % from the earlier base (-1.1, 0, 0) (docs/task.md).
    assert ik.grasp_reach(giver_bank(env)).mean() >= 0.9
    # The start pose: palm facing the giver as at the nominal grasp, and a solvable IK target.
    palm = body_poses(ik.model, RECEIVER, env.scene.receiver_start_q)["palm"]
    start_r = Rotation.from_quat(env.task.grasp_frame_quat)
    assert (Rotation.from_quat(palm[3:]) * start_r.inv()).magnitude() < 1e-3
    _, reached = ik.solve(palm[None, :3].astype(np.float64), Rotation.from_quat([env.task.grasp_frame_quat]))
    assert reached.all()
