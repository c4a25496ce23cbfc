"""Training machinery behind ``python -m handover.train``: RSL-RL's runner, checkpoints, config glue.

Importing this package pulls in torch and RSL-RL; ``handover.train`` imports it only after Hydra
has composed (and validated) the config.
"""

from handover.runner.checkpoints import (
    CheckpointMismatchError,
    checkpoint_name,
    latest_checkpoint,
    read_checkpoint,
    resolve_checkpoint,
)
from handover.runner.config import runner_config, seed_everything, settle_sim
from handover.runner.distributed import Rank, process_group, settle_rank
from handover.runner.runner import HandoverRunner, ProgressLogger, TimeBudgetExhausted, acting_runner

__all__ = [
    "CheckpointMismatchError",
    "HandoverRunner",
    "ProgressLogger",
    "Rank",
    "TimeBudgetExhausted",
    "acting_runner",
    "checkpoint_name",
    "latest_checkpoint",
    "process_group",
    "read_checkpoint",
    "resolve_checkpoint",
    "runner_config",
    "seed_everything",
    "settle_rank",
    "settle_sim",
]
