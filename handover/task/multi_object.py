"""Several objects as one RSL-RL ``VecEnv``: one :class:`~handover.task.env.HandoverEnv` per object,
their worlds side by side (``objects=[prism,cylinder,...]`` in ``handover.train``). :func:`object_configs`,
the per-object configs, also serves ``handover.imitate``, which keeps one env per object for its experts.

The policy sees no object identity (the 17 policy observations are the same for every object), so one
actor trained here must find actions that serve every object. Each object's env keeps its own scene,
CUDA graph, giver pose bank and curriculum; a step runs them one after the other on the same device.
"""

from __future__ import annotations

import copy
import dataclasses
from typing import Any

import torch
from omegaconf import DictConfig
from rsl_rl.env import VecEnv
from tensordict import TensorDict


def object_configs(cfg: DictConfig) -> dict[str, DictConfig]:
    """Per object of ``cfg.objects`` (conf/object presets), ``cfg`` with that ``object`` group and no
    ``objects`` list; ``cfg`` itself under its own object when the list is empty or absent. The ``object.*``
    values in which ``cfg.object`` differs from its own preset (the command line's, say ``object.mass=0.1``)
    apply to every object."""
    from omegaconf import OmegaConf

    from handover.sim.config import group_preset

    objects = list(cfg.get("objects") or [])
    if not objects:
        return {cfg.object.name: cfg}
    if len(set(objects)) < len(objects):
        raise ValueError(f"objects={objects} names an object twice")
    given = OmegaConf.to_container(cfg.object, resolve=True)
    preset = OmegaConf.to_container(group_preset("object", cfg.object.name))
    changed = {key: value for key, value in given.items() if preset.get(key) != value}
    configs = {}
    for name in objects:
        configs[name] = copy.deepcopy(cfg)
        configs[name].object = OmegaConf.merge(group_preset("object", name), changed)
        configs[name].objects = []
    return configs


class MultiObjectEnv(VecEnv):
    """The worlds of several single-object envs as one batch, in the order of ``envs``.

    ``extras["log"]`` holds each object's episode statistics under ``/<object><key>`` (say
    ``/cylinder/episode/success``) and, under the plain key, their mean over the objects that logged it
    (each object weighs the same, however many of its episodes ended: the goal is every object handed
    over, not the easiest one often).

    Args:
        envs: Object name -> its env; all on one device, with the same actions, observation groups and
            episode length.
    """

    def __init__(self, envs: dict[str, VecEnv]):
        if not envs:
            raise ValueError("MultiObjectEnv needs at least one object's env")

        def signature(env: VecEnv) -> tuple:
            return env.device, env.num_actions, env.max_episode_length, sorted(env.get_observations().keys())

        first = next(iter(envs.values()))
        for name, env in envs.items():
            if signature(env) != signature(first):
                raise ValueError(f"object {name!r}: (device, actions, episode length, observation groups) "
                                 f"{signature(env)} differ from the first object's {signature(first)}")  # fmt: skip
        self.envs = dict(envs)
        self.sizes = [env.num_envs for env in envs.values()]
        self.num_envs = sum(self.sizes)
        self.num_actions = first.num_actions
        self.max_episode_length = first.max_episode_length
        self.device = first.device
        self.cfg = {name: dataclasses.asdict(env.cfg) for name, env in envs.items()}  # the run's metrics store it

    @property
    def episode_length_buf(self) -> torch.Tensor:
        """Steps taken in each world's current episode (a copy, objects in order); assignable."""
        return torch.cat([env.episode_length_buf for env in self.envs.values()])

    @episode_length_buf.setter
    def episode_length_buf(self, value: torch.Tensor) -> None:
        for env, part in zip(self.envs.values(), value.split(self.sizes), strict=True):
            env.episode_length_buf = part

    def get_observations(self) -> TensorDict:
        return torch.cat([env.get_observations() for env in self.envs.values()])

    def reset(self) -> TensorDict:
        """Start a new episode in every world of every object; returns the observations."""
        return torch.cat([env.reset() for env in self.envs.values()])

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        """Each object's worlds step on their slice of ``actions`` (num_envs, num_actions).

        Raises:
            ValueError: ``actions`` is not a tensor of that shape, or an object's env refuses its slice.
        """
        expected = (self.num_envs, self.num_actions)
        if not isinstance(actions, torch.Tensor) or tuple(actions.shape) != expected:
            got = tuple(actions.shape) if isinstance(actions, torch.Tensor) else type(actions).__name__
            raise ValueError(f"actions must be a torch.Tensor of shape (num_envs, num_actions) = {expected}, got {got}")
        results = [env.step(part) for env, part in zip(self.envs.values(), actions.split(self.sizes), strict=True)]
        obs, rewards, dones, extras = zip(*results, strict=True)
        merged: dict[str, Any] = {"time_outs": torch.cat([e["time_outs"] for e in extras])}
        logs = {name: e["log"] for name, e in zip(self.envs, extras, strict=True) if "log" in e}
        if logs:
            merged["log"] = self._merged_log(logs)
        return torch.cat(obs), torch.cat(rewards), torch.cat(dones), merged

    @staticmethod
    def _merged_log(logs: dict[str, dict[str, float]]) -> dict[str, float]:
        merged = {f"/{name}{key}": value for name, log in logs.items() for key, value in log.items()}
        for key in dict.fromkeys(key for log in logs.values() for key in log):
            values = [log[key] for log in logs.values() if key in log]
            merged[key] = sum(values) / len(values)
        return merged

    def state_dict(self) -> dict[str, dict]:
        """Each object's env state (its curriculum level), by object."""
        return {name: env.state_dict() for name, env in self.envs.items()}

    def load_state_dict(self, state: dict) -> None:
        """Restore :meth:`state_dict`'s result: each object its own entry (an object without one keeps its
        configured start); a single-object run's state (resumed here) goes to every object."""
        for env in self.envs.values():
            env.load_state_dict(state)
