"""Env configs from ``conf/`` for the task tests (CPU sim, small reset banks)."""

from __future__ import annotations

from omegaconf import OmegaConf

from handover.sim.config import compose_config


def env_cfg(*, num_envs: int = 4, perturbation: str = "none", seed: int = 0, sim: str = "cpu",
            object_name: str = "prism", curriculum: str = "none", **task) -> dict:  # fmt: skip
    """The env groups ``conf/train.yaml`` composes (CPU sim by default) as a plain dict, with ``task`` overrides."""
    cfg = compose_config([f"sim={sim}", f"perturbation={perturbation}", f"seed={seed}", f"sim.num_envs={num_envs}",
                          f"object={object_name}", f"curriculum={curriculum}"])  # fmt: skip
    values = OmegaConf.to_container(cfg, resolve=True)
    values["task"].update({"bank_size": 128, **task})
    del values["agent"]  # the env alone: episode statistics in extras["log"] at every step
    return values
