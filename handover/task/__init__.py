"""The handover task: :class:`HandoverEnv` (an RSL-RL ``VecEnv``) and :func:`make_env`.

``make_env(cfg)`` takes the composed app config (groups ``sim``, ``scene``, ``object``, ``reward``,
``perturbation``, ``task``; optional top-level ``seed``, ``agent`` and ``objects``), as ``conf/train.yaml``
gives it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from handover.task.config import EnvConfig, PerturbationConfig, TaskConfig, env_config

if TYPE_CHECKING:
    from handover.task.env import HandoverEnv
    from handover.task.multi_object import MultiObjectEnv


def make_env(cfg: Any) -> HandoverEnv | MultiObjectEnv:
    """Build the :class:`HandoverEnv` of a composed config (dict or OmegaConf node); with a non-empty
    ``objects`` list (an OmegaConf node), a :class:`~handover.task.multi_object.MultiObjectEnv` of one
    such env of ``num_envs`` worlds per object."""
    from handover.task.env import HandoverEnv

    if not cfg.get("objects"):
        return HandoverEnv(env_config(cfg))
    from handover.task.multi_object import MultiObjectEnv, object_configs

    return MultiObjectEnv({name: HandoverEnv(env_config(c)) for name, c in object_configs(cfg).items()})


def __getattr__(name: str):
    # HandoverEnv imports torch, Warp and Newton: load it only when asked for.
    if name == "HandoverEnv":
        from handover.task.env import HandoverEnv

        return HandoverEnv
    raise AttributeError(name)


__all__ = ["EnvConfig", "HandoverEnv", "PerturbationConfig", "TaskConfig", "env_config", "make_env"]
