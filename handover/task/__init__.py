"""The handover task: :class:`HandoverEnv` (an RSL-RL ``VecEnv``) and :func:`make_env`.

``make_env(cfg)`` takes the composed app config (groups ``sim``, ``scene``, ``object``, ``reward``,
``perturbation``, ``task``; optional top-level ``seed`` and ``agent``), as ``conf/train.yaml`` gives it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from handover.task.config import EnvConfig, PerturbationConfig, TaskConfig, env_config

if TYPE_CHECKING:
    from handover.task.env import HandoverEnv


def make_env(cfg: Any) -> HandoverEnv:
    """Build the :class:`HandoverEnv` of a composed config (dict or OmegaConf node)."""
    from handover.task.env import HandoverEnv

    return HandoverEnv(env_config(cfg))


def __getattr__(name: str):
    # HandoverEnv imports torch, Warp and Newton: load it only when asked for.
    if name == "HandoverEnv":
        from handover.task.env import HandoverEnv

        return HandoverEnv
    raise AttributeError(name)


__all__ = ["EnvConfig", "HandoverEnv", "PerturbationConfig", "TaskConfig", "env_config", "make_env"]
