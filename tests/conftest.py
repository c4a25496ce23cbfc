"""Shared pytest fixtures: the Warp device(s) to test on, and the ``gpu`` marker."""

import pytest


def _devices() -> list[str]:
    import warp as wp

    return ["cpu"] + (["cuda:0"] if wp.is_cuda_available() else [])


@pytest.fixture(params=_devices())
def device(request) -> str:
    """Warp device name: always "cpu", plus "cuda:0" where CUDA is present."""
    return request.param


def pytest_collection_modifyitems(config, items):
    """Deselect (not skip) ``gpu``-marked tests where there is no CUDA device: CI has none."""
    import warp as wp

    if wp.is_cuda_available():
        return
    deselected = [item for item in items if "gpu" in item.keywords]
    if deselected:
        config.hook.pytest_deselected(items=deselected)
        items[:] = [item for item in items if "gpu" not in item.keywords]
