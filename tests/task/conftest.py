"""Fixtures of the task tests."""

import numpy as np
import pytest


@pytest.fixture
def rng() -> np.random.Generator:
    """A fixed-seed generator: the task tests compare runs, so their inputs must replay exactly."""
    return np.random.default_rng(1234)
