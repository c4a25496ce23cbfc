"""``python -m handover.train`` that also dumps each rank's end state, for ``test_distributed.py``.

Run as ``torchrun ... -m tests.train.rank_dump [overrides]`` with ``RANK_DUMP_DIR`` set: after
training, every rank saves ``rank<r>.pt`` there with its actor's state dict (weights and observation
normaliser), its env's seed, torch's seed and the env's last observations.
"""

from __future__ import annotations

import os
import runpy
from pathlib import Path

import torch

import handover.runner


class DumpingRunner(handover.runner.HandoverRunner):
    def learn(self, *args, **kwargs) -> None:
        super().learn(*args, **kwargs)
        state = {
            "actor": self.alg.get_policy().state_dict(),
            "env_seed": self.env.cfg.seed,
            "torch_seed": torch.initial_seed(),
            "observations": self.env.get_observations()["policy"],
        }
        torch.save(state, Path(os.environ["RANK_DUMP_DIR"]) / f"rank{self.gpu_global_rank}.pt")


handover.runner.HandoverRunner = DumpingRunner  # handover.train imports it from there when it runs

if __name__ == "__main__":
    # As __main__, as with ``python -m``: Hydra then finds conf/ next to the file, not as a module.
    runpy.run_module("handover.train", run_name="__main__", alter_sys=True)
