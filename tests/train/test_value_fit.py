"""The critic's explained variance (``Value/explained_variance``) against a float64 NumPy reference."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from handover.runner.runner import explained_variance


def reference(values: np.ndarray, returns: np.ndarray) -> float:
    returns, values = returns.astype(np.float64), values.astype(np.float64)
    return 1.0 - np.var(returns - values, ddof=1) / np.var(returns, ddof=1)


@pytest.mark.parametrize("seed", range(5))
def test_matches_numpy_on_random_rollouts(seed):
    """Rollout-shaped (steps, worlds, 1) float32 targets, values that fit them partly, at a return scale of 1e3."""
    rng = np.random.default_rng(seed)
    returns = (1e3 * rng.standard_normal((24, 64, 1))).astype(np.float32)
    values = (rng.uniform(0, 1) * returns + 300 * rng.standard_normal(returns.shape)).astype(np.float32)
    assert explained_variance(torch.from_numpy(values), torch.from_numpy(returns)) == pytest.approx(
        reference(values, returns), rel=1e-6, abs=1e-9
    )


def test_exact_fit_mean_and_worse_than_mean():
    returns = torch.randn(24, 16, 1, generator=torch.Generator().manual_seed(0)) * 50 + 1000
    assert explained_variance(returns.clone(), returns) == pytest.approx(1.0)
    assert explained_variance(returns + 123.0, returns) == pytest.approx(1.0), "an offset does not count"
    assert explained_variance(torch.full_like(returns, 7.0), returns) == pytest.approx(0.0, abs=1e-12)
    assert explained_variance(-returns, returns) == pytest.approx(-3.0), "Var(2 r) / Var(r) = 4"


def test_constant_returns_have_none():
    returns = torch.full((4, 4, 1), 2.5)
    assert math.isnan(explained_variance(torch.randn(4, 4, 1), returns))
