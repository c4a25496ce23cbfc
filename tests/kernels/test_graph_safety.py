"""The launch wrappers never synchronise, read back or allocate, so a step can be graph-captured."""

import numpy as np
import pytest
import warp as wp

from handover.kernels import (
    REWARD_TERM_NAMES,
    RewardConfig,
    contact_layout,
    create_reward_state,
    distance_params_from_config,
    launch_aggregate_contacts,
    launch_compute_handover_reward,
    launch_compute_reward_distances,
    launch_reset_reward_state,
    reward_params_from_config,
)

from ._helpers import ALLEGRO_LAYOUT, random_poses, transforms

FORBIDDEN = [
    (wp, "synchronize"),
    (wp, "synchronize_device"),
    (wp, "synchronize_stream"),
    (wp, "copy"),
    (wp, "zeros"),
    (wp, "empty"),
    (wp, "full"),
    (wp, "clone"),
    (wp.array, "numpy"),
    (wp.array, "list"),
    (wp.array, "__init__"),
]


def make_buffers(rng, n, device):
    cfg = RewardConfig()
    units, thumb = contact_layout(cfg, ALLEGRO_LAYOUT)
    s = len(ALLEGRO_LAYOUT)
    force = rng.exponential(0.5, size=(n, s)).astype(np.float32) * (rng.random((n, s)) < 0.2)
    b = {
        "poses": [transforms(*random_poses(rng, n), device) for _ in range(4)],
        "force": wp.array(force, dtype=float, device=device),
        "units": wp.array(units, dtype=wp.int32, device=device),
        "thumb": wp.array(thumb, dtype=wp.bool, device=device),
        "robots": wp.array(rng.uniform(0, 1, n).astype(np.float32), dtype=float, device=device),
        "object": wp.array(rng.uniform(0, 1, n).astype(np.float32), dtype=float, device=device),
        "success": wp.array(rng.random(n) < 0.2, dtype=wp.bool, device=device),
        "slipped": wp.array(rng.random(n) < 0.2, dtype=wp.bool, device=device),
        "mask": wp.array(rng.random(n) < 0.3, dtype=wp.bool, device=device),
        "contact": wp.zeros((n, s), dtype=wp.bool, device=device),
        "sums": [wp.zeros(n, dtype=float, device=device) for _ in range(3)],
        "count": wp.zeros(n, dtype=wp.int32, device=device),
        "grasp": wp.zeros(n, dtype=wp.bool, device=device),
        "dist": [wp.zeros(n, dtype=wp.vec3, device=device) for _ in range(3)],
        "state": create_reward_state(n, device),
        "reward": wp.zeros(n, dtype=float, device=device),
        "terms": wp.zeros((n, len(REWARD_TERM_NAMES)), dtype=float, device=device),
        "dparams": distance_params_from_config(cfg),
        "rparams": reward_params_from_config(cfg),
    }
    return b


def step(b, cfg: RewardConfig | None = None):
    """One policy step's reward work followed by a masked reset, as the task layer would do it."""
    cfg = cfg or RewardConfig()
    launch_aggregate_contacts(
        force=b["force"],
        force_threshold=cfg.contact_force_threshold,
        weight_units=b["units"],
        thumb_mask=b["thumb"],
        grasp_threshold_units=cfg.grasp_threshold_units,
        contact=b["contact"],
        weighted=b["sums"][0],
        count=b["count"],
        thumb_weighted=b["sums"][1],
        nonthumb_weighted=b["sums"][2],
        grasp=b["grasp"],
    )
    hand, back, grasp, target = b["poses"]
    launch_compute_reward_distances(
        hand_pose=hand,
        back_pose=back,
        grasp_pose=grasp,
        target_pose=target,
        params=b["dparams"],
        hand_distance=b["dist"][0],
        back_distance=b["dist"][1],
        target_distance=b["dist"][2],
    )
    launch_compute_handover_reward(
        hand_distance=b["dist"][0],
        back_distance=b["dist"][1],
        target_distance=b["dist"][2],
        robots_distance=b["robots"],
        object_distance=b["object"],
        contact=b["contact"],
        contact_weight_units=b["units"],
        contact_thumb_mask=b["thumb"],
        success=b["success"],
        slipped=b["slipped"],
        params=b["rparams"],
        state=b["state"],
        reward=b["reward"],
        terms=b["terms"],
    )
    launch_reset_reward_state(mask=b["mask"], hand_distance=b["dist"][0], state=b["state"])


def snapshot(b):
    return [
        b["reward"].numpy(),
        b["terms"].numpy(),
        b["state"].prev_distance.numpy(),
        b["state"].grasped.numpy(),
        b["state"].phase.numpy(),
        b["contact"].numpy(),
    ]


def test_step_needs_no_host_round_trip(rng, device, monkeypatch):
    """Run a step with every synchronising, reading or allocating Warp call made to raise; on CUDA
    run the next step from a captured graph. Both must equal two plain eager steps."""
    seed = int(rng.integers(2**31))
    b = make_buffers(np.random.default_rng(seed), 256, device)
    twin = make_buffers(np.random.default_rng(seed), 256, device)

    def forbidden(*args, **kwargs):
        raise AssertionError("a launch wrapper synchronised, read back or allocated")

    with monkeypatch.context() as patch:
        for owner, name in FORBIDDEN:
            patch.setattr(owner, name, forbidden)
        with pytest.raises(AssertionError, match="synchronised"):
            b["reward"].numpy()  # the guard is live
        step(b)
    if wp.get_device(device).is_cuda:
        with wp.ScopedCapture(device=device) as capture:
            step(b)
        wp.capture_launch(capture.graph)
    else:
        step(b)
    step(twin)
    step(twin)
    for got, expected in zip(snapshot(b), snapshot(twin), strict=True):
        np.testing.assert_array_equal(got, expected)
    assert np.isfinite(snapshot(b)[0]).all()
