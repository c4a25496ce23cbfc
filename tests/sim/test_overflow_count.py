"""Which bits of the solver's overflow observable count as a contact/constraint buffer overflow."""

from __future__ import annotations

import mujoco_warp
import numpy as np
import pytest
import warp as wp
from newton.solvers import SolverMuJoCo

from handover.sim.contacts import count_overflows

CONVERGENCE = [mujoco_warp.OverflowType.ITERATIONS, mujoco_warp.OverflowType.LS_ITERATIONS]
# Single-bit flags only: before Python 3.11, iterating a Flag class also yields NONE and ALL.
CAPACITY = [
    flag
    for flag in [*mujoco_warp.OverflowType, *SolverMuJoCo.OverflowBits]
    if int(flag).bit_count() == 1 and flag not in CONVERGENCE
]


def _count(bits_per_step: list[list[int]], device: str) -> np.ndarray:
    count = wp.zeros(len(bits_per_step[0]), dtype=wp.int32, device=device)
    for bits in bits_per_step:
        bits_array = wp.array(np.array(bits, dtype=np.int32), dtype=wp.int32, device=device)
        wp.launch(count_overflows, dim=len(bits), inputs=[bits_array], outputs=[count], device=device)
    return count.numpy()


def test_every_capacity_bit_counts_and_the_iteration_limits_do_not(device):
    bits = [int(flag) for flag in CAPACITY + CONVERGENCE] + [0]
    counted = _count([bits], device)
    np.testing.assert_array_equal(counted, [1] * len(CAPACITY) + [0] * len(CONVERGENCE) + [0])


@pytest.mark.parametrize("limit", CONVERGENCE, ids=lambda flag: flag.name)
def test_a_capacity_overflow_counts_also_beside_an_iteration_limit(device, limit):
    both = int(limit | mujoco_warp.OverflowType.NARROWPHASE)
    np.testing.assert_array_equal(_count([[both, int(limit)]], device), [1, 0])


def test_counts_accumulate_per_world_over_physics_steps(device):
    nconmax = int(SolverMuJoCo.OverflowBits.SOLVER_NCONMAX)
    ls_limit = int(mujoco_warp.OverflowType.LS_ITERATIONS)
    steps = np.random.default_rng(7).choice([0, nconmax, ls_limit, nconmax | ls_limit], size=(7, 5))
    expected = ((steps & nconmax) != 0).sum(axis=0)
    np.testing.assert_array_equal(_count(steps.tolist(), device), expected)
