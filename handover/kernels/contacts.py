"""Contact aggregation of the receiver hand's S sensor slots, batched over worlds.

Weights come as integer micro-units (``round(w * 1e6)``, see
:func:`handover.kernels.config.contact_layout`) and are summed as int32, so every weighted sum of
weights with at most six decimals is exact and the strict grasp rule "non-thumb sum > 0.4" has no
rounding border: one fingertip (400000 units) does not pass, fingertip + other (550000) passes.
Float weighted sums are ``units / 1e6``, the float32 nearest to the exact decimal sum.
"""

from __future__ import annotations

import warp as wp

WEIGHT_SCALE = wp.constant(1.0e6)
"""Micro-units per unit weight (:data:`handover.kernels.config.CONTACT_WEIGHT_SCALE`)."""


@wp.func
def contact_tally(
    contact: wp.array2d[wp.bool],
    world: int,
    weight_units: wp.array[wp.int32],
    thumb_mask: wp.array[wp.bool],
) -> wp.vec4i:
    """Integer contact sums of one world.

    Returns:
        ``(weighted units, contact count, thumb contact count, non-thumb weighted units)``.
    """
    # Warp needs int(0), not 0, for variables that a dynamic loop mutates.
    total = int(0)  # noqa: UP018, RUF046
    count = int(0)  # noqa: UP018, RUF046
    thumb_count = int(0)  # noqa: UP018, RUF046
    thumb_units = int(0)  # noqa: UP018, RUF046
    for s in range(contact.shape[1]):
        if contact[world, s]:
            units = weight_units[s]
            total += units
            count += 1
            if thumb_mask[s]:
                thumb_count += 1
                thumb_units += units
    return wp.vec4i(total, count, thumb_count, total - thumb_units)


@wp.func
def contact_grasp(tally: wp.vec4i, grasp_threshold_units: int) -> bool:
    """Grasp condition: a thumb sensor in contact and non-thumb weighted sum strictly above threshold."""
    return tally[2] > 0 and tally[3] > grasp_threshold_units


@wp.func
def units_to_weight(units: int) -> float:
    """Integer micro-units to a float weight [-] (exact below 2**24 units, i.e. sums below 16.7)."""
    return float(units) / WEIGHT_SCALE


@wp.kernel
def aggregate_contacts(
    force: wp.array2d[float],
    force_threshold: float,
    weight_units: wp.array[wp.int32],
    thumb_mask: wp.array[wp.bool],
    grasp_threshold_units: int,
    # outputs
    contact: wp.array2d[wp.bool],
    weighted: wp.array[float],
    count: wp.array[wp.int32],
    thumb_weighted: wp.array[float],
    nonthumb_weighted: wp.array[float],
    grasp: wp.array[wp.bool],
):
    """Per-sensor contact Booleans and their sums; one thread per world."""
    i = wp.tid()
    for s in range(force.shape[1]):
        contact[i, s] = force[i, s] > force_threshold
    tally = contact_tally(contact, i, weight_units, thumb_mask)
    weighted[i] = units_to_weight(tally[0])
    count[i] = tally[1]
    thumb_weighted[i] = units_to_weight(tally[0] - tally[3])
    nonthumb_weighted[i] = units_to_weight(tally[3])
    grasp[i] = contact_grasp(tally, grasp_threshold_units)


def launch_aggregate_contacts(
    *,
    force: wp.array,
    force_threshold: float,
    weight_units: wp.array,
    thumb_mask: wp.array,
    grasp_threshold_units: int,
    contact: wp.array,
    weighted: wp.array,
    count: wp.array,
    thumb_weighted: wp.array,
    nonthumb_weighted: wp.array,
    grasp: wp.array,
) -> None:
    """Launch :func:`aggregate_contacts`.

    Args:
        force: contact force magnitude of each sensor against the object [N], float32,
            shape (world_count, S).
        force_threshold: a sensor is in contact when its force is strictly above this [N].
        weight_units: weight of each sensor in micro-units, int32, shape (S,).
        thumb_mask: true for thumb sensors, bool, shape (S,).
        grasp_threshold_units: grasp threshold in micro-units (``RewardConfig.grasp_threshold_units``).
        contact: output contact Booleans c, bool, shape (world_count, S).
        weighted: output c . w_c [-], float32, shape (world_count,).
        count: output number of sensors in contact, int32, shape (world_count,).
        thumb_weighted: output weighted sum of thumb sensors [-], shape (world_count,).
        nonthumb_weighted: output weighted sum of the other sensors [-], shape (world_count,).
        grasp: output grasp condition (not sticky), bool, shape (world_count,).
    """
    wp.launch(
        aggregate_contacts,
        dim=force.shape[0],
        inputs=[force, force_threshold, weight_units, thumb_mask, grasp_threshold_units],
        outputs=[contact, weighted, count, thumb_weighted, nonthumb_weighted, grasp],
        device=force.device,
    )
