"""Fixtures of the kernel tests: a freshly seeded random generator per test."""

import os

import numpy as np
import pytest


@pytest.fixture
def rng() -> np.random.Generator:
    """New random draws on every run; the seed is printed (shown on failure) and can be replayed
    with ``HANDOVER_TEST_SEED=<seed>``."""
    seed = int(os.environ.get("HANDOVER_TEST_SEED", np.random.SeedSequence().entropy))
    print(f"HANDOVER_TEST_SEED={seed}")
    return np.random.default_rng(seed)
