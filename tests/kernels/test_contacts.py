"""Contact aggregation and the grasp rule against an exact rational reference."""

import numpy as np
import pytest
import warp as wp
from hypothesis import given, settings
from hypothesis import strategies as st
from reference.contacts_ref import all_subsets, exact_sums, grasp_exact, nearest_float32

from handover.kernels import CONTACT_WEIGHT_SCALE, RewardConfig, contact_layout, launch_aggregate_contacts

from ._helpers import ALLEGRO_LAYOUT


def aggregate(
    contact: np.ndarray,
    units: np.ndarray,
    thumb: np.ndarray,
    threshold_units: int,
    device,
    force: np.ndarray | None = None,
    force_threshold: float = 0.5,
):
    """Run the kernel; contact Booleans go in as forces 1 N / 0 N against a 0.5 N threshold."""
    n, s = contact.shape
    if force is None:
        force = contact.astype(np.float32)
    out = {
        "contact": wp.zeros((n, s), dtype=wp.bool, device=device),
        "weighted": wp.zeros(n, dtype=float, device=device),
        "count": wp.zeros(n, dtype=wp.int32, device=device),
        "thumb_weighted": wp.zeros(n, dtype=float, device=device),
        "nonthumb_weighted": wp.zeros(n, dtype=float, device=device),
        "grasp": wp.zeros(n, dtype=wp.bool, device=device),
    }
    launch_aggregate_contacts(
        force=wp.array(force, dtype=float, device=device),
        force_threshold=force_threshold,
        weight_units=wp.array(units, dtype=wp.int32, device=device),
        thumb_mask=wp.array(thumb, dtype=wp.bool, device=device),
        grasp_threshold_units=threshold_units,
        **out,
    )
    return {k: v.numpy() for k, v in out.items()}


def check_against_exact(contact, weights, thumb, threshold, device):
    units = np.array([round(w * CONTACT_WEIGHT_SCALE) for w in weights], dtype=np.int32)
    got = aggregate(contact, units, np.asarray(thumb), round(threshold * CONTACT_WEIGHT_SCALE), device)
    expected = exact_sums(contact, weights, thumb, threshold)
    np.testing.assert_array_equal(got["contact"], contact)
    np.testing.assert_array_equal(got["count"], expected["count"])
    np.testing.assert_array_equal(got["grasp"], expected["grasp"])
    for key in ("weighted", "thumb_weighted", "nonthumb_weighted"):
        # Integer accumulation: each float sum is the correctly rounded exact decimal sum.
        np.testing.assert_array_equal(got[key], nearest_float32(expected[key], expected["den"]), err_msg=key)
    return got, expected


def test_every_sensor_subset_of_the_allegro_layout(device):
    """Enumerate all 2^17 contact subsets of the real layout in one launch, against exact sums."""
    units, thumb = contact_layout(RewardConfig(), ALLEGRO_LAYOUT)
    weights = units / CONTACT_WEIGHT_SCALE
    got, expected = check_against_exact(all_subsets(len(ALLEGRO_LAYOUT)), weights, thumb, 0.4, device)
    # The enumeration must really contain subsets sitting on the border (non-thumb sum == 0.4).
    border = expected["nonthumb_weighted"] * 10 == 4 * expected["den"]
    assert border.sum() > 0 and not got["grasp"][border].any()
    np.testing.assert_allclose(got["weighted"].max(), 8.55, rtol=1e-7)


@pytest.mark.parametrize(
    ("active", "grasp"),
    [
        (["thumb"], False),
        (["thumb", "fingertip"], False),  # 0.4 is not > 0.4
        (["thumb", "palm"], False),  # 0.4 again
        (["thumb", "thumb", "palm"], False),  # thumb weight never counts as non-thumb
        (["thumb", "other", "other"], False),  # 0.3
        (["thumb", "other", "other", "other"], True),  # 0.45
        (["thumb", "fingertip", "other"], True),  # 0.55
        (["thumb", "proximal"], True),  # 0.65
        (["proximal", "medial", "fingertip", "palm"], False),  # no thumb
    ],
)
def test_grasp_border_cases(active, grasp, device):
    """Table of sums around the 0.4 border, checked against the rule and the exact reference."""
    layout = ["thumb", "thumb", "fingertip", "palm", "proximal", "medial", "other", "other", "other"]
    row = np.zeros((1, len(layout)), dtype=bool)
    for name in active:
        row[0, next(i for i, n in enumerate(layout) if n == name and not row[0, i])] = True
    assert row.sum() == len(active)
    units, thumb = contact_layout(RewardConfig(), layout)
    weights = units / CONTACT_WEIGHT_SCALE
    got, _ = check_against_exact(row, weights, thumb, 0.4, device)
    assert bool(got["grasp"][0]) == grasp == grasp_exact(row[0], weights, thumb, 0.4)


@pytest.mark.parametrize("threshold", [0.3, 0.45, 0.55, 0.8, 0.95, 1.3])
def test_threshold_equal_to_an_achievable_sum_does_not_pass(threshold, device):
    """Thresholds that equal some non-thumb sum (0.15 * 3, 0.4 + 0.15, 0.65 + 0.15, ...) stay strict."""
    layout = ["thumb", "fingertip", "fingertip", "palm", "proximal", "medial", "other", "other", "other"]
    units, thumb = contact_layout(RewardConfig(), layout)
    weights = units / CONTACT_WEIGHT_SCALE
    got, expected = check_against_exact(all_subsets(len(layout)), weights, thumb, threshold, device)
    on_border = expected["nonthumb_weighted"] * 100 == round(threshold * 100) * expected["den"]
    assert on_border.any() and not got["grasp"][on_border].any()


@settings(max_examples=25, deadline=None)
@given(
    units=st.lists(st.integers(min_value=0, max_value=1_000_000), min_size=1, max_size=10),
    thumb_bits=st.integers(min_value=0, max_value=2**10 - 1),
    pick=st.integers(min_value=0, max_value=2**10 - 1),
)
def test_arbitrary_decimal_weights_match_exact_rationals(units, thumb_bits, pick):
    """For any weights with six decimals and a threshold equal to one of their subset sums, the
    kernel agrees with exact rational arithmetic on every subset."""
    weights = [u / CONTACT_WEIGHT_SCALE for u in units]
    thumb = [(thumb_bits >> i) & 1 == 1 for i in range(len(units))]
    contact = all_subsets(len(units))
    threshold = float(contact[pick % len(contact)] @ np.array(units)) / CONTACT_WEIGHT_SCALE
    check_against_exact(contact, weights, thumb, threshold, "cpu")


def test_force_threshold_is_strict(rng, device):
    """A sensor is in contact only when its force is strictly above the threshold."""
    layout = ALLEGRO_LAYOUT
    units, thumb = contact_layout(RewardConfig(), layout)
    force = rng.exponential(0.05, size=(1024, len(layout))).astype(np.float32)
    force[rng.random(force.shape) < 0.3] = 0.0
    force[:, 0] = 0.02  # exactly at the threshold: no contact
    got = aggregate(
        np.zeros_like(force, dtype=bool), units, thumb, 400000, device, force=force, force_threshold=0.02
    )
    expected_contact = force > np.float32(0.02)
    np.testing.assert_array_equal(got["contact"], expected_contact)
    assert not got["contact"][:, 0].any()
    expected = exact_sums(expected_contact, units / CONTACT_WEIGHT_SCALE, thumb, 0.4)
    np.testing.assert_array_equal(got["count"], expected["count"])
    np.testing.assert_array_equal(got["grasp"], expected["grasp"])
