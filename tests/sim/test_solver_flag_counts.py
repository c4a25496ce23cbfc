"""Which bits of the solver's overflow observable count as a buffer overflow, and which as an iteration limit."""

from __future__ import annotations

import mujoco_warp
import numpy as np
import pytest
import warp as wp
from newton.solvers import SolverMuJoCo

from handover.sim.contacts import count_solver_flags

ITERATION_LIMITS = [mujoco_warp.OverflowType.ITERATIONS, mujoco_warp.OverflowType.LS_ITERATIONS]
# Single-bit flags only: before Python 3.11, iterating a Flag class also yields NONE and ALL.
CAPACITY = [
    flag
    for flag in [*mujoco_warp.OverflowType, *SolverMuJoCo.OverflowBits]
    if int(flag).bit_count() == 1 and flag not in ITERATION_LIMITS
]


def _count(bits_per_step: list[list[int]], device: str) -> tuple[np.ndarray, np.ndarray]:
    """(overflow steps, iteration-limit steps) per world after launching once per physics step."""
    worlds = len(bits_per_step[0])
    overflows = wp.zeros(worlds, dtype=wp.int32, device=device)
    limits = wp.zeros(worlds, dtype=wp.int32, device=device)
    for bits in bits_per_step:
        bits_array = wp.array(np.array(bits, dtype=np.int32), dtype=wp.int32, device=device)
        wp.launch(count_solver_flags, dim=worlds, inputs=[bits_array], outputs=[overflows, limits], device=device)
    return overflows.numpy(), limits.numpy()


def test_every_capacity_bit_is_an_overflow_and_only_the_limits_are_iteration_limits(device):
    bits = [int(flag) for flag in CAPACITY + ITERATION_LIMITS] + [0]
    overflows, limits = _count([bits], device)
    np.testing.assert_array_equal(overflows, [1] * len(CAPACITY) + [0] * len(ITERATION_LIMITS) + [0])
    np.testing.assert_array_equal(limits, [0] * len(CAPACITY) + [1] * len(ITERATION_LIMITS) + [0])


@pytest.mark.parametrize("limit", ITERATION_LIMITS, ids=lambda flag: flag.name)
def test_a_step_with_both_kinds_of_bit_counts_in_both(device, limit):
    both = int(limit | mujoco_warp.OverflowType.NARROWPHASE)
    overflows, limits = _count([[both, int(limit), int(mujoco_warp.OverflowType.NARROWPHASE)]], device)
    np.testing.assert_array_equal(overflows, [1, 0, 1])
    np.testing.assert_array_equal(limits, [1, 1, 0])


def test_counts_accumulate_per_world_over_physics_steps(device):
    nconmax = int(SolverMuJoCo.OverflowBits.SOLVER_NCONMAX)
    ls_limit = int(mujoco_warp.OverflowType.LS_ITERATIONS)
    both_limits = int(mujoco_warp.OverflowType.ITERATIONS | mujoco_warp.OverflowType.LS_ITERATIONS)
    steps = np.random.default_rng(7).choice([0, nconmax, ls_limit, both_limits, nconmax | ls_limit], size=(9, 5))
    overflows, limits = _count(steps.tolist(), device)
    np.testing.assert_array_equal(overflows, ((steps & nconmax) != 0).sum(axis=0))
    # A step at both limits is one unconverged step, not two.
    np.testing.assert_array_equal(limits, ((steps & both_limits) != 0).sum(axis=0))
