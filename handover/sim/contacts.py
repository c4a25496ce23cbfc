"""Contact sensing by role: one pass over the solver's exported contacts fills per-world force sums.

Every shape gets a role (receiver link, giver arm, giver hand, object, ground) once at
build time; :func:`accumulate_contact_forces` then runs one thread per contact slot, with no host
synchronisation, so it sits inside the captured control step.
"""

from __future__ import annotations

import mujoco_warp
import warp as wp
from newton.solvers import SolverMuJoCo

ROLE_NONE = wp.constant(0)
ROLE_RECEIVER = wp.constant(1)
ROLE_GIVER = wp.constant(2)
ROLE_GIVER_HAND = wp.constant(3)
ROLE_OBJECT = wp.constant(4)
ROLE_GROUND = wp.constant(5)


@wp.func
def _is_giver(role: int) -> bool:
    return role == ROLE_GIVER or role == ROLE_GIVER_HAND


@wp.kernel
def accumulate_contact_forces(
    contact_count: wp.array(dtype=wp.int32),
    contact_shape0: wp.array(dtype=wp.int32),
    contact_shape1: wp.array(dtype=wp.int32),
    contact_force: wp.array(dtype=wp.spatial_vector),
    shape_role: wp.array(dtype=wp.int32),
    shape_sensor: wp.array(dtype=wp.int32),
    shape_world: wp.array(dtype=wp.int32),
    # outputs
    receiver_sensor_force: wp.array2d(dtype=wp.float32),
    giver_object_force: wp.array(dtype=wp.float32),
    object_ground_force: wp.array(dtype=wp.float32),
    receiver_ground_force: wp.array(dtype=wp.float32),
    receiver_giver_force: wp.array(dtype=wp.float32),
):
    """Add |f| of each contact [N] to the per-world sums its two shapes' roles select."""
    i = wp.tid()
    if i >= contact_count[0]:
        return
    s0 = contact_shape0[i]
    s1 = contact_shape1[i]
    if s0 < 0 or s1 < 0:
        return
    f = wp.length(wp.spatial_top(contact_force[i]))
    world = wp.max(shape_world[s0], shape_world[s1])  # the ground is global (world -1)
    if world < 0:
        return
    r0 = shape_role[s0]
    r1 = shape_role[s1]
    # Order the pair so that the role with the smaller id comes first.
    if r1 < r0:
        r0, r1 = r1, r0
        s0, s1 = s1, s0
    if r0 == ROLE_RECEIVER and r1 == ROLE_OBJECT:
        k = shape_sensor[s0]
        if k >= 0:
            wp.atomic_add(receiver_sensor_force, world, k, f)
    if r0 == ROLE_GIVER_HAND and r1 == ROLE_OBJECT:
        wp.atomic_add(giver_object_force, world, f)
    if r0 == ROLE_OBJECT and r1 == ROLE_GROUND:
        wp.atomic_add(object_ground_force, world, f)
    if r0 == ROLE_RECEIVER and r1 == ROLE_GROUND:
        wp.atomic_add(receiver_ground_force, world, f)
    if r0 == ROLE_RECEIVER and _is_giver(r1):
        wp.atomic_add(receiver_giver_force, world, f)


ITERATION_LIMIT_BITS = wp.constant(
    int(mujoco_warp.OverflowType.ITERATIONS | mujoco_warp.OverflowType.LS_ITERATIONS)
)
"""Bits of the solver's overflow observable that mean a physics step stopped at its solver or
line-search iteration limit: an unconverged step, not lost contacts (grasps often hit ``ls_iterations``)."""
CAPACITY_OVERFLOW_BITS = wp.constant(
    int(mujoco_warp.OverflowType.ALL & ~ITERATION_LIMIT_BITS)
    | int(SolverMuJoCo.OverflowBits.CONTACT_PIPELINE | SolverMuJoCo.OverflowBits.SOLVER_NCONMAX)
)
"""Bits of the solver's overflow observable that mean contacts or constraints were dropped."""


@wp.kernel
def count_solver_flags(
    overflow_bits: wp.array(dtype=wp.int32),
    # outputs
    overflow_count: wp.array(dtype=wp.int32),
    iteration_limit_count: wp.array(dtype=wp.int32),
):
    """Count, per world, the physics steps whose contact or constraint buffers overflowed, and apart
    from them the steps that stopped at an iteration limit (a diagnostic of solver convergence)."""
    w = wp.tid()
    bits = overflow_bits[w]
    if (bits & CAPACITY_OVERFLOW_BITS) != 0:
        overflow_count[w] = overflow_count[w] + 1
    if (bits & ITERATION_LIMIT_BITS) != 0:
        iteration_limit_count[w] = iteration_limit_count[w] + 1
