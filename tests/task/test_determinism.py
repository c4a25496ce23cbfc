"""Seeded, reproducible envs: one seed replays bit for bit, through a plain dict or an OmegaConf node."""

from __future__ import annotations

import torch

from handover.sim.config import compose_config

from ._helpers import env_cfg

STEPS = 50


def _rollout(env, actions: torch.Tensor) -> list[torch.Tensor]:
    out = [env.get_observations()["policy"]]
    for a in actions:
        obs, rewards, dones, _ = env.step(a)
        out += [obs["policy"], rewards, dones]
    return out


def test_same_seed_same_first_steps_other_seed_differs(rng):
    from handover.task import make_env

    actions = torch.as_tensor(rng.uniform(-1.0, 1.0, (STEPS, 2, 9)), dtype=torch.float32)
    first = _rollout(make_env(env_cfg(num_envs=2, seed=3)), actions)
    # The same seed through the OmegaConf node (as the training app passes it), with the critic group on.
    cfg = compose_config(["sim=cpu", "sim.num_envs=2", "seed=3", "task.bank_size=128", "task.critic_obs=true"])
    env = make_env(cfg)
    assert env.cfg.task.log_interval == cfg.agent.num_steps_per_env
    critic = env.get_observations()["critic"]
    # velocities 12, giver palm 7, hand joints 16, contacts 21, phase 4, grasp 1, distances 6, progress 1
    assert critic.shape == (2, 68) and torch.isfinite(critic).all()
    second = _rollout(env, actions)
    for a, b in zip(first, second, strict=True):
        assert torch.equal(a, b)
    other = make_env(env_cfg(num_envs=2, seed=4)).get_observations()["policy"]
    assert not torch.equal(other[:, 7:14], first[0][:, 7:14])  # other giver poses, other grasp frames
