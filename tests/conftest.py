"""Shared pytest fixtures: the Warp device(s) to test on and the ``gpu`` marker skip."""

import pytest


def _devices() -> list[str]:
    import warp as wp

    return ["cpu"] + (["cuda:0"] if wp.is_cuda_available() else [])


@pytest.fixture(params=_devices())
def device(request) -> str:
    """Warp device name: always "cpu", plus "cuda:0" where CUDA is present."""
    return request.param


def pytest_collection_modifyitems(config, items):
    import warp as wp

    if wp.is_cuda_available():
        return
    skip = pytest.mark.skip(reason="needs a CUDA device")
    for item in items:
        if "gpu" in item.keywords:
            item.add_marker(skip)
