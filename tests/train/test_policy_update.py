"""What an update did to the actor (``Update/*``, :func:`policy_update_stats`) against float64 NumPy references."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from handover.runner.runner import policy_update_stats

CLIP = 0.2


def reference(new_log_prob: np.ndarray, old_log_prob: np.ndarray, advantages: np.ndarray, clip: float) -> dict:
    log_ratio = new_log_prob.astype(np.float64).ravel() - old_log_prob.astype(np.float64).ravel()
    ratio = np.exp(log_ratio)
    adv = advantages.astype(np.float64).ravel()
    adv = (adv - adv.mean()) / adv.std(ddof=1)
    clipped = np.minimum(adv * ratio, adv * np.clip(ratio, 1 - clip, 1 + clip))
    return {
        "surrogate_gain": np.mean(adv * (ratio - 1)),
        "clipped_surrogate_gain": np.mean(clipped - adv),
        "clip_fraction": np.mean(np.abs(ratio - 1) > clip),
        "approx_kl": np.mean(ratio - 1 - log_ratio),
    }


def stats(new_log_prob, old_log_prob, advantages, clip=CLIP) -> dict[str, float]:
    as_tensor = torch.from_numpy
    return policy_update_stats(as_tensor(new_log_prob), as_tensor(old_log_prob), as_tensor(advantages), clip)


@pytest.mark.parametrize("seed", range(5))
def test_matches_numpy_on_random_rollouts(seed):
    """Rollout-shaped float32 log-likelihoods, new ones spread around the old by up to a third in the ratio
    (so that some fall outside the clip), advantages at a return scale with an offset."""
    rng = np.random.default_rng(seed)
    old = (-20 + 5 * rng.standard_normal((24, 64, 1))).astype(np.float32)
    new = (old[..., 0] + rng.uniform(0.05, 0.3) * rng.standard_normal((24, 64))).astype(np.float32)
    advantages = (40 + 300 * rng.standard_normal((24, 64, 1))).astype(np.float32)
    expected = reference(new, old, advantages, CLIP)
    assert 0 < expected["clip_fraction"] < 1, "the draw exercises both sides of the clip"
    assert stats(new, old, advantages) == pytest.approx(expected, rel=1e-5, abs=1e-9)


def test_an_unchanged_actor_gains_and_moves_nothing():
    rng = np.random.default_rng(0)
    old = rng.standard_normal((8, 16, 1)).astype(np.float32)
    result = stats(old[..., 0].copy(), old, rng.standard_normal((8, 16, 1)).astype(np.float32))
    assert result == {"surrogate_gain": 0.0, "clipped_surrogate_gain": 0.0, "clip_fraction": 0.0, "approx_kl": 0.0}


def test_advantages_count_only_by_their_standardised_values():
    rng = np.random.default_rng(1)
    old = rng.standard_normal(512)
    new = old + 0.3 * rng.standard_normal(512)
    advantages = rng.standard_normal(512)
    assert stats(new, old, 1e3 * advantages - 7.0) == pytest.approx(stats(new, old, advantages), rel=1e-9)


def test_approx_kl_estimates_the_gaussian_kl():
    """Actions drawn from the old N(0, 1); the new policy N(0.3, 1): KL(old || new) = 0.3**2 / 2."""
    actions = np.random.default_rng(2).standard_normal(200_000)
    old, new = -0.5 * actions**2, -0.5 * (actions - 0.3) ** 2  # the common normalising constant cancels
    result = stats(new, old, np.random.default_rng(3).standard_normal(200_000))
    assert result["approx_kl"] == pytest.approx(0.3**2 / 2, rel=0.05)


def test_a_move_unrelated_to_the_advantages_loses_only_under_the_clip():
    """Ratios drawn apart from the advantages: the unclipped objective does not move on average, the clipped
    one falls (PPO's pessimism), so a positive ``Loss/surrogate`` need not mean a move against the advantages."""
    rng = np.random.default_rng(4)
    old = np.zeros(400_000)
    new = 0.3 * rng.standard_normal(400_000)
    result = stats(new, old, rng.standard_normal(400_000))
    assert abs(result["surrogate_gain"]) < 0.005
    assert result["clipped_surrogate_gain"] < -0.01
    assert result["clip_fraction"] > 0.3


def test_a_move_along_the_advantages_gains_under_both():
    rng = np.random.default_rng(5)
    advantages = rng.standard_normal(100_000)
    old = np.zeros(100_000)
    new = 0.1 * advantages  # likelier where the advantage is positive
    result = stats(new, old, advantages)
    assert result["surrogate_gain"] > 0.05 and result["clipped_surrogate_gain"] > 0.05
    negated = stats(-new, old, advantages)
    assert negated["surrogate_gain"] < -0.05 and negated["clipped_surrogate_gain"] < -0.05
