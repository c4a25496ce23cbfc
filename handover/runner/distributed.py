"""Training on several GPUs of one host: ``torchrun --nproc_per_node=K -m handover.train`` (docs/training.md).

torchrun starts K processes (ranks) and sets ``WORLD_SIZE``, ``RANK`` and ``LOCAL_RANK`` in each.
Every rank simulates its own worlds on its own device with its own seed; RSL-RL's distributed PPO
broadcasts rank 0's networks at the start, averages the gradients, the KL of the adaptive learning
rate and the observation normaliser's statistics over the ranks, so all ranks keep the same policy.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from dataclasses import dataclass

import torch
import torch.distributed as dist
from omegaconf import DictConfig


@dataclass(frozen=True)
class Rank:
    """This process's place in a torchrun job; ``Rank()`` (0 of 1) without torchrun."""

    rank: int = 0
    local_rank: int = 0
    world_size: int = 1

    @classmethod
    def from_env(cls) -> Rank:
        """Read torchrun's environment variables, as RSL-RL does."""
        return cls(int(os.getenv("RANK", "0")), int(os.getenv("LOCAL_RANK", "0")), int(os.getenv("WORLD_SIZE", "1")))

    @property
    def is_distributed(self) -> bool:
        return self.world_size > 1

    @property
    def is_main(self) -> bool:
        """Rank 0: the one that logs and writes the run dir."""
        return self.rank == 0


def settle_rank(cfg: DictConfig, rank: Rank) -> None:
    """Give this rank its own devices and seed in ``cfg`` (in place); call after ``settle_sim``.

    A CUDA ``sim.device`` or ``device`` becomes ``cuda:LOCAL_RANK``, also as Warp's and torch's
    current device, so that nothing lands on GPU 0 by default; ``cpu`` stays. ``seed`` becomes
    ``seed + rank`` (the env's seed and torch's), so the ranks collect different experience. Nothing
    changes in a single process.
    """
    if not rank.is_distributed:
        return
    gpu = f"cuda:{rank.local_rank}"
    if str(cfg.sim.device).startswith("cuda"):
        cfg.sim.device = gpu
    if cfg.device is not None and str(cfg.device).startswith("cuda"):
        cfg.device = gpu
    if gpu in (cfg.sim.device, cfg.device):
        import warp as wp

        wp.set_device(gpu)
        torch.cuda.set_device(rank.local_rank)
    cfg.seed += rank.rank


@contextlib.contextmanager
def process_group(rank: Rank, device: str) -> Iterator[None]:
    """Join the ranks' process group for the block: NCCL for a CUDA policy device, gloo for ``cpu``.

    Does nothing in a single process.

    Raises:
        ValueError: ``device`` is neither ``cpu`` nor this rank's GPU.
    """
    if not rank.is_distributed:
        yield
        return
    if device not in ("cpu", f"cuda:{rank.local_rank}"):
        raise ValueError(f"rank {rank.rank}: device {device!r} is neither cpu nor cuda:{rank.local_rank} (LOCAL_RANK)")
    backend = "gloo" if device == "cpu" else "nccl"
    dist.init_process_group(backend=backend, rank=rank.rank, world_size=rank.world_size)
    try:
        yield
    finally:
        dist.destroy_process_group()


def broadcast_flag(flag: bool, device: str) -> bool:
    """Return rank 0's ``flag`` on every rank, for decisions all ranks must take together."""
    tensor = torch.tensor([int(flag)], device=device)
    dist.broadcast(tensor, src=0)
    return bool(tensor.item())
