"""A tiny VecEnv with the handover env's interface, for the app tests (``env_factory=tests.train.fake_env:make_env``).

Observation group ``policy`` of 17 values (``+fake_env.obs_dim=N`` changes it), 9 actions, episodes of
8 steps; the reward is minus the distance of a point that the actions push. It logs
``extras["log"]["/reward/distance"]`` and ``["/episode/success"]`` as the real env does.
"""

from __future__ import annotations

import torch
from omegaconf import DictConfig
from rsl_rl.env import VecEnv
from tensordict import TensorDict

NUM_ACTIONS = 9
EPISODE_LENGTH = 8


class FakeHandoverEnv(VecEnv):
    def __init__(self, cfg: DictConfig) -> None:
        self.cfg = cfg
        self.num_envs = int(cfg.sim.num_envs)
        self.num_actions = NUM_ACTIONS
        self.max_episode_length = EPISODE_LENGTH
        self.device = "cpu"
        self.obs_dim = int(cfg.get("fake_env", {}).get("obs_dim", 17))
        self.episode_length_buf = torch.zeros(self.num_envs, dtype=torch.long)
        self._generator = torch.Generator().manual_seed(int(cfg.seed))
        self._point = torch.zeros(self.num_envs, self.obs_dim)

    def get_observations(self) -> TensorDict:
        return TensorDict({"policy": self._point.clone()}, batch_size=[self.num_envs])

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        push = torch.zeros_like(self._point)
        width = min(self.obs_dim, NUM_ACTIONS)
        push[:, :width] = actions[:, :width].clamp(-1.0, 1.0)
        noise = 0.01 * torch.randn(self._point.shape, generator=self._generator)
        self._point = self._point + 0.1 * push + noise
        distance = self._point.norm(dim=-1)
        self.episode_length_buf += 1
        time_outs = self.episode_length_buf >= self.max_episode_length
        self.episode_length_buf[time_outs] = 0
        self._point[time_outs] = 0.0
        extras = {
            "time_outs": time_outs,
            "log": {"/reward/distance": -distance.mean(), "/episode/success": (distance < 0.1).float().mean()},
        }
        return self.get_observations(), -distance, time_outs.long(), extras


def make_env(cfg: DictConfig) -> FakeHandoverEnv:
    return FakeHandoverEnv(cfg)
