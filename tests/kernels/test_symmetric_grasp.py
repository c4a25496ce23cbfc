"""The grasp frame turned by the object's symmetry to the hand frame's nearest, against a float64 search over the
allowed turns, and its invariants."""

import numpy as np
import pytest
import warp as wp
from scipy.spatial.transform import Rotation

from handover.kernels.task_frames import nearest_symmetric_grasp

from ._helpers import BATCH, as_f32, random_poses, random_quats, transforms


@wp.kernel
def eval_nearest(grasp: wp.array[wp.transform], hand: wp.array[wp.transform], symmetry: int, axis: wp.vec3,
                 out: wp.array[wp.transform]):  # fmt: skip
    i = wp.tid()
    out[i] = nearest_symmetric_grasp(grasp[i], hand[i], symmetry, axis)


def nearest(grasp, hand, symmetry, axis, device):
    out = wp.zeros(len(grasp[0]), dtype=wp.transform, device=device)
    inputs = [transforms(*grasp, device), transforms(*hand, device), symmetry, wp.vec3(*axis)]
    wp.launch(eval_nearest, dim=len(grasp[0]), inputs=inputs, outputs=[out], device=device)
    return out.numpy().astype(np.float64)


def turned_angles(q_grasp, q_hand, axis, angles):
    """(N, len(angles)) angle [rad] between each hand orientation and its grasp turned by each angle about axis."""
    hand = Rotation.from_quat(q_hand)
    return np.stack([(hand.inv() * Rotation.from_quat(q_grasp) * Rotation.from_rotvec(a * axis)).magnitude()
                     for a in angles], axis=1)  # fmt: skip


def random_axis(rng):
    axis = rng.normal(size=3)
    return as_f32(axis / np.linalg.norm(axis))


@pytest.mark.parametrize("symmetry", [2, 4, 6])
def test_the_turn_is_the_allowed_one_nearest_the_hand(rng, device, symmetry):
    grasp, hand, axis = random_poses(rng), random_poses(rng), random_axis(rng)
    out = nearest(grasp, hand, symmetry, axis, device)
    allowed = turned_angles(grasp[1], hand[1], axis, 2 * np.pi * np.arange(symmetry) / symmetry)
    got = (Rotation.from_quat(hand[1]).inv() * Rotation.from_quat(out[:, 3:])).magnitude()
    np.testing.assert_allclose(got, allowed.min(axis=1), atol=2e-4)
    # one of the allowed turns exactly: the frame turned back from the grasp is a multiple of 2π/n about the axis
    turn = Rotation.from_quat(grasp[1]).inv() * Rotation.from_quat(out[:, 3:])
    rotvec = turn.as_rotvec()
    np.testing.assert_allclose(np.cross(rotvec, axis), 0.0, atol=2e-4)
    multiples = (rotvec @ axis) / (2 * np.pi / symmetry)
    np.testing.assert_allclose(multiples, np.round(multiples), atol=2e-4)
    np.testing.assert_allclose(out[:, :3], grasp[0], atol=1e-6)  # the origin stays on the axis


def test_a_round_object_is_taken_at_the_hands_twist(rng, device):
    """Symmetry 0 (any turn): no turn about the axis brings the frame nearer the hand (a dense search), and what
    is left is the swing, at most the unturned frame's angle."""
    grasp, hand, axis = random_poses(rng), random_poses(rng), random_axis(rng)
    out = nearest(grasp, hand, 0, axis, device)
    got = (Rotation.from_quat(hand[1]).inv() * Rotation.from_quat(out[:, 3:])).magnitude()
    searched = turned_angles(grasp[1], hand[1], axis, np.linspace(-np.pi, np.pi, 721))
    assert (got <= searched.min(axis=1) + 1e-4).all()
    assert (got <= turned_angles(grasp[1], hand[1], axis, [0.0])[:, 0] + 1e-5).all()
    # the hand's own twist: a grasp frame that differs from the hand by a turn about the axis alone is matched
    twisted = (Rotation.from_quat(hand[1]) * Rotation.from_rotvec(rng.uniform(-np.pi, np.pi, (BATCH, 1)) * axis))
    out = nearest((hand[0], as_f32(twisted.as_quat())), hand, 0, axis, device)
    np.testing.assert_allclose((Rotation.from_quat(hand[1]).inv() * Rotation.from_quat(out[:, 3:])).magnitude(),
                               0.0, atol=2e-3)  # fmt: skip


@pytest.mark.parametrize("symmetry", [0, 4])
def test_either_quaternion_sign_gives_the_same_frame(rng, device, symmetry):
    grasp, (t_hand, q_hand), axis = random_poses(rng), random_poses(rng), random_axis(rng)
    a = nearest(grasp, (t_hand, q_hand), symmetry, axis, device)
    b = nearest((grasp[0], -grasp[1]), (t_hand, -q_hand), symmetry, axis, device)
    gap = (Rotation.from_quat(a[:, 3:]).inv() * Rotation.from_quat(b[:, 3:])).magnitude()
    assert gap.max() < 2e-3


def test_symmetry_one_leaves_the_frame_as_it_is(rng, device):
    grasp, hand = random_poses(rng), (random_poses(rng)[0], random_quats(rng))
    out = nearest(grasp, hand, 1, random_axis(rng), device)
    gap = (Rotation.from_quat(grasp[1]).inv() * Rotation.from_quat(out[:, 3:])).magnitude()
    assert gap.max() < 1e-3
