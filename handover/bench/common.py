"""What every bench measures the same way: GPU memory in use, and which kernel cache it loads from."""

from __future__ import annotations


def gpu_memory(device) -> dict:
    """``{"gpu_memory_used_gib": ...}`` on a CUDA device (total minus free: the CUDA context and torch's
    cache included), ``{}`` on the CPU."""
    if not device.is_cuda:
        return {}
    import torch

    free, total = torch.cuda.mem_get_info(device.ordinal)
    return {"gpu_memory_used_gib": round((total - free) / 2**30, 2)}


def use_kernel_cache(path: str | None) -> None:
    """Point Warp's kernel cache at ``path`` (an empty dir measures a cold start); None keeps the default."""
    import warp as wp

    if path:
        wp.config.kernel_cache_dir = path
