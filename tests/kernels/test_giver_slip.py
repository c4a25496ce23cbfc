"""The giver slip measured while training (``track_giver_slip``, ``reset_giver_slip``) against a float64 NumPy
reference of the evaluation's interpenetration rule, on random trajectories with resets."""

import numpy as np
import pytest
import warp as wp
from scipy.spatial.transform import Rotation

from handover.kernels import episode as ek
from handover.kernels.task_frames import TaskParams

from ._helpers import random_poses

BODIES, PALM, OBJECT = 3, 1, 2
"""Bodies per world, and the giver palm's and the object's indices among them."""
DT = 0.02


@wp.kernel
def track(body_q: wp.array[wp.transform], force: wp.array[float], step: wp.array[wp.int64], params: TaskParams,
          slip_history: wp.array2d[wp.vec3], slipped: wp.array[wp.bool]):  # fmt: skip
    w = wp.tid()
    ek.track_giver_slip(body_q, force, step[w], w, params, slip_history, slipped)


def task_params(slip_speed: float) -> TaskParams:
    params = TaskParams()
    params.bodies_per_world, params.giver_palm_body, params.object_body = BODIES, PALM, OBJECT
    params.control_dt, params.giver_release_force, params.slip_speed = DT, 0.0, slip_speed
    return params


def reference_slipped(palm, obj, force, resets, window, slip_speed):
    """(T, N) the flag after each step: the object centre in the palm frame (float64), its displacement over
    ``window`` steps (from the reset state for the first ones) over their duration, while the force is > 0."""
    steps, n = force.shape
    in_palm = np.stack([Rotation.from_quat(palm[t, :, 3:]).inv().apply(obj[t] - palm[t, :, :3])
                        for t in range(steps + 1)])  # fmt: skip  (row 0: the reset state)
    flags, slipped = np.zeros((steps, n), dtype=bool), np.zeros(n, dtype=bool)
    start = np.zeros(n, dtype=int)  # the row of each world's reset state
    for t in range(1, steps + 1):
        before = np.maximum(t - window, start)
        speed = np.linalg.norm(in_palm[t] - in_palm[before, np.arange(n)], axis=1) / (window * DT)
        slipped |= (force[t - 1] > 0.0) & (speed > slip_speed)
        flags[t - 1] = slipped
        # a reset after step t: its state is row t's (the kernels read the reset bodies), a new episode
        slipped &= ~resets[t - 1]
        start = np.where(resets[t - 1], t, start)
    return flags


@pytest.mark.parametrize("window", [1, 3, 5])
def test_slip_matches_the_reference_on_random_trajectories(rng, device, window):
    """Random palm poses and object positions drifting step by step, the giver touching on random steps, worlds
    reset at random: the kernels' flag after every step is the reference's."""
    n, steps, slip_speed = 256, 24, 0.5
    palm = np.stack([np.concatenate(random_poses(rng, n), axis=1) for _ in range(steps + 1)])
    palm[..., :3] *= 0.05  # palms near one another across steps
    obj = np.cumsum(rng.normal(0.0, 0.01, (steps + 1, n, 3)), axis=0)  # object speeds about 0.5 m/s
    force = rng.exponential(1.0, (steps, n)) * (rng.random((steps, n)) < 0.7)
    resets = rng.random((steps, n)) < 0.08
    expected = reference_slipped(palm, obj, force, resets, window, slip_speed)
    assert expected.any() and not expected.all(), "the trajectories must both slip and not"

    params = task_params(slip_speed)
    body_q = np.zeros((n * BODIES, 7), dtype=np.float32)
    body_q[:, 6] = 1.0

    def bodies(t):
        body_q[PALM::BODIES], body_q[OBJECT::BODIES, :3] = palm[t], obj[t]
        return wp.array(body_q, dtype=wp.transform, device=device)

    history = wp.zeros((window, n), dtype=wp.vec3, device=device)
    slipped = wp.zeros(n, dtype=wp.bool, device=device)
    wp.launch(ek.reset_giver_slip, dim=n, inputs=[wp.ones(n, dtype=wp.bool, device=device), bodies(0), params],
              outputs=[history, slipped], device=device)  # fmt: skip
    step = np.zeros(n, dtype=np.int64)
    for t in range(1, steps + 1):
        step += 1
        state = bodies(t)
        wp.launch(track, dim=n, inputs=[state, wp.array(force[t - 1], dtype=float, device=device),
                                        wp.array(step, dtype=wp.int64, device=device), params],
                  outputs=[history, slipped], device=device)  # fmt: skip
        np.testing.assert_array_equal(slipped.numpy(), expected[t - 1], err_msg=f"step {t}")
        reset = resets[t - 1]
        wp.launch(ek.reset_giver_slip, dim=n, inputs=[wp.array(reset, dtype=wp.bool, device=device), state, params],
                  outputs=[history, slipped], device=device)  # fmt: skip
        step[reset] = 0


def test_the_window_is_whole_control_steps():
    assert [ek.window_steps(w, 1 / 60) for w in (0.1, 0.001, 0.125)] == [6, 1, 8]
