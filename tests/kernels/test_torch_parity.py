"""The bench's PyTorch baseline computes the same reward step as the Warp kernels."""

import numpy as np
import pytest
import torch

from handover.bench.torch_reward import TorchReward
from handover.kernels import (
    RewardConfig,
    contact_layout,
    distance_params_from_config,
    reward_params_from_config,
)

from ._helpers import ALLEGRO_LAYOUT, random_poses
from .test_graph_safety import make_buffers, step


@pytest.mark.parametrize(("needs_hold", "needs_clean"), [(False, False), (True, False), (False, True)])
@pytest.mark.parametrize("distance", ["dq", "euler", "matrix"])
def test_torch_reward_matches_warp(distance, needs_hold, needs_clean, rng):
    """Two steps with a masked reset in between: rewards, terms and state agree to float32 precision."""
    cfg = RewardConfig(distance=distance, manipulation_needs_hold=needs_hold, success_bonus_needs_clean=needs_clean,
                       slip_penalty=250.0)  # fmt: skip
    n = 1024
    b = make_buffers(rng, n, "cpu")
    b["dparams"], b["rparams"] = distance_params_from_config(cfg), reward_params_from_config(cfg)
    # Bias towards grasps so that the post-grasp branch is exercised too.
    force = b["force"].numpy()
    force[rng.random(n) < 0.3, :] = 1.0
    b["force"].assign(force)
    units, thumb = contact_layout(cfg, ALLEGRO_LAYOUT)
    ref = TorchReward(cfg, units, thumb, n, "cpu")
    poses = [(torch.tensor(p.numpy()[:, :3]), torch.tensor(p.numpy()[:, 3:])) for p in b["poses"]]
    args = [torch.tensor(b[k].numpy()) for k in ("robots", "object", "force", "success", "slipped")]

    for _ in range(2):
        step(b, cfg)
        reward, terms, hand = ref.step(*poses, *args)
        mask = torch.tensor(b["mask"].numpy())
        ref.reset(mask, hand[:, 0])
        np.testing.assert_allclose(b["dist"][0].numpy(), hand.numpy(), rtol=1e-5, atol=1e-5)
        np.testing.assert_allclose(b["terms"].numpy(), terms.numpy(), rtol=1e-5, atol=1e-5)
        np.testing.assert_allclose(b["reward"].numpy(), reward.numpy(), rtol=1e-5, atol=1e-4)
        s = b["state"]
        np.testing.assert_allclose(s.prev_distance.numpy(), ref.prev.numpy(), rtol=1e-5, atol=1e-5)
        np.testing.assert_array_equal(s.grasped.numpy(), ref.grasped.numpy())
        np.testing.assert_array_equal(s.grasp_bonus_paid.numpy(), ref.grasp_paid.numpy())
        np.testing.assert_array_equal(s.success_bonus_paid.numpy(), ref.success_paid.numpy())
        np.testing.assert_array_equal(s.slip_penalty_paid.numpy(), ref.slip_paid.numpy())
        np.testing.assert_array_equal(s.phase.numpy(), ref.phase.numpy())
        # New poses for the second step so that approaching/receding both occur.
        for p, tp in zip(b["poses"], poses, strict=True):
            t, q = random_poses(rng, n)
            p.assign(np.concatenate([t, q], 1).astype(np.float32))
            tp[0].copy_(torch.as_tensor(t, dtype=torch.float32))
            tp[1].copy_(torch.as_tensor(q, dtype=torch.float32))
    assert ref.grasped.any() and (~ref.grasped).any()
