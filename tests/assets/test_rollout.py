"""A short PD rollout of each USD robot in Newton matches native MuJoCo on the composed model.

This checks what the static comparisons cannot: units of the drive gains (USD stores them per
degree), armature, limits and gravity compensation acting together. Contacts are off in both
(the robot's own pairs are filtered in Newton, only parent/child pairs in native MuJoCo).
MuJoCo C runs on both sides (``use_mujoco_cpu``), so the comparison needs no Warp kernels.

Targets stay below force saturation on purpose: Newton clamps a drive's effort at the joint
(``jnt_actfrcrange``) where the menagerie clamps the actuator (``forcerange``), and under
``implicitfast`` MuJoCo keeps the drive's damping derivative in the first case only, so saturated
joints move differently (docs/assets.md, "Importer differences").
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import warp as wp
from newton.solvers import SolverMuJoCo

from handover.assets import ROBOTS, robot_usd_path
from handover.assets.compose import compose_robot

from ._helpers import load_usd

DT = 1.0 / 275.0  # the task's physics step [s]
STEPS = 50
STEP = 0.04  # target offset [rad]: below every drive's saturation (force limit / kp >= 0.05 rad)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_rollout_matches_native_mujoco(name):
    native = compose_robot(ROBOTS[name]).compile()
    native.opt.timestep = DT
    native.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    hinges = [native.joint(j).name for j in range(native.njnt)]
    lo, hi = native.jnt_range.T.copy()
    lo[~native.jnt_limited.astype(bool)], hi[~native.jnt_limited.astype(bool)] = -np.pi, np.pi
    rng = np.random.default_rng(1)
    start = rng.uniform(0.9 * lo + 0.1 * hi, 0.1 * lo + 0.9 * hi)
    target = start + rng.uniform(-STEP, STEP, start.shape)

    data = mujoco.MjData(native)
    data.qpos[native.jnt_qposadr] = start
    data.ctrl[:] = target[native.actuator_trnid[:, 0]]
    for _ in range(STEPS):
        mujoco.mj_step(native, data)

    builder = load_usd(robot_usd_path(name))
    coord = {
        label.rsplit("/", 1)[-1]: builder.joint_q_start[j] for j, label in enumerate(builder.joint_label)
    }
    index = [coord[h.rsplit("/", 1)[-1]] for h in hinges]
    model = builder.finalize()
    q = model.joint_q.numpy().copy()
    q[index] = start
    goal = np.zeros_like(q)
    goal[index] = target
    state, state_next, control = model.state(), model.state(), model.control()
    state.joint_q.assign(q)
    control.joint_target_q.assign(wp.array(goal, dtype=float))
    opt = native.opt
    solver = SolverMuJoCo(
        model,
        use_mujoco_cpu=True,
        disable_contacts=True,
        integrator="implicitfast",
        cone="elliptic",
        impratio=opt.impratio,
        iterations=opt.iterations,
        ls_iterations=opt.ls_iterations,
        tolerance=opt.tolerance,
    )
    for _ in range(STEPS):
        solver.step(state, state_next, control, None, DT)
        state, state_next = state_next, state
    np.testing.assert_allclose(state.joint_q.numpy()[index], data.qpos[native.jnt_qposadr], atol=1e-5)
    assert np.abs(data.qpos[native.jnt_qposadr] - start).max() > 0.5 * STEP  # the drives did move the robot
