"""From the composed Hydra config of ``conf/train.yaml`` to the sim settings and RSL-RL's ``train_cfg``."""

from __future__ import annotations

import logging
import random
from typing import Any

from omegaconf import DictConfig, OmegaConf

from handover.sim.config import CONF_DIR

log = logging.getLogger(__name__)

CPU_PRESET = CONF_DIR / "sim" / "cpu.yaml"
APP_ONLY_AGENT_KEYS = ("num_envs", "max_iterations")
"""Keys of ``conf/agent/*.yaml`` read by the app; the rest is RSL-RL's ``train_cfg``."""
EXPERT_GUIDED_PPO = "handover.runner.expert_ppo:ExpertGuidedPPO"
"""The algorithm of a training with ``expert.coef`` != 0, in place of RSL-RL's PPO."""


def settle_sim(cfg: DictConfig) -> None:
    """Fix ``sim.device`` and the world count in ``cfg`` (in place) before the env is built.

    A CUDA sim device without a CUDA device falls back to the CPU preset's device and world count
    (``conf/sim/cpu.yaml``), logged in one line; the other ``sim`` keys stay. Otherwise ``num_envs``
    (null: the sim preset's) sets ``sim.num_envs``. Both keys end up equal.
    """
    if str(cfg.sim.device).startswith("cuda"):
        import warp as wp

        if not wp.is_cuda_available():
            cpu = OmegaConf.load(CPU_PRESET)
            log.warning(
                "no CUDA device: sim.device=%s falls back to the CPU preset (sim.device=%s, num_envs=%d)",
                cfg.sim.device,
                cpu.device,
                cpu.num_envs,
            )
            cfg.sim.device, cfg.num_envs = cpu.device, cpu.num_envs
    cfg.num_envs = cfg.sim.num_envs = cfg.num_envs if cfg.num_envs is not None else cfg.sim.num_envs


def seed_everything(seed: int) -> None:
    """Seed Python's, NumPy's and torch's global RNGs (the env seeds its own from ``cfg.seed``)."""
    import numpy as np
    import torch

    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


def runner_config(cfg: DictConfig, *, env_steps_per_iteration: int, metrics_file: str) -> dict[str, Any]:
    """Return a fresh RSL-RL 6.1.0 ``train_cfg`` (plain dict) for one ``OnPolicyRunner``.

    Args:
        cfg: The composed app config; ``cfg.agent`` minus the app-only keys is the runner config, its
            algorithm :data:`EXPERT_GUIDED_PPO` with ``cfg.expert``'s weights where ``expert.coef`` != 0.
        env_steps_per_iteration: ``num_envs * num_steps_per_env``, for the metrics' env-step axis.
        metrics_file: The metrics file to create in the run dir (``next_metrics_file_name``).
    """
    train_cfg = OmegaConf.to_container(cfg.agent, resolve=True)
    assert isinstance(train_cfg, dict)
    for key in APP_ONLY_AGENT_KEYS:
        train_cfg.pop(key, None)
    expert = cfg.get("expert")
    if expert is not None and float(expert.coef) != 0:
        algorithm = train_cfg["algorithm"]
        if algorithm["class_name"] != "PPO":
            raise ValueError(f"expert.coef={expert.coef} guides RSL-RL's PPO, not agent.algorithm.class_name="
                             f"{algorithm['class_name']}")  # fmt: skip
        algorithm.update(class_name=EXPERT_GUIDED_PPO, expert_coef=float(expert.coef),
                         expert_decay=float(expert.decay))  # fmt: skip
    train_cfg["save_interval"] = cfg.save_interval
    train_cfg["logger"] = {
        "class_name": "handover.logging:McapLogWriter",
        "env_steps_per_iteration": env_steps_per_iteration,
        "resumed_iteration": -1,  # HandoverRunner.load sets both from the checkpoint
        "resumed_env_steps": 0,
        "run_config": OmegaConf.to_yaml(cfg, resolve=True),
        "file_name": metrics_file,
    }
    return train_cfg
