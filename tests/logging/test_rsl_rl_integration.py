"""RSL-RL 6.1.0's OnPolicyRunner logs through McapLogWriter into metrics.mcap."""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np
import pytest
import torch
from mcap.reader import make_reader
from rsl_rl.env import VecEnv
from rsl_rl.runners import OnPolicyRunner
from tensordict import TensorDict

from handover.logging import read_metadata, read_metrics

NUM_ENVS = 4
NUM_STEPS_PER_ENV = 6


@dataclass
class TinyEnvCfg:
    episode_length: int = 4


class TinyVecEnv(VecEnv):
    """Point mass pushed by the action; reward is minus the distance to the origin."""

    def __init__(self, cfg: TinyEnvCfg, *, interrupt_at_step: int | None = None) -> None:
        self.cfg = cfg
        self.interrupt_at_step = interrupt_at_step
        self.step_count = 0
        self.num_envs = NUM_ENVS
        self.num_actions = 2
        self.max_episode_length = cfg.episode_length
        self.episode_length_buf = torch.zeros(NUM_ENVS, dtype=torch.long)
        self.device = "cpu"
        self._position = torch.zeros(NUM_ENVS, 2)

    def get_observations(self) -> TensorDict:
        return TensorDict({"policy": self._position.clone()}, batch_size=[NUM_ENVS])

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        self.step_count += 1
        if self.step_count == self.interrupt_at_step:
            raise KeyboardInterrupt
        self._position = self._position + 0.1 * actions.clamp(-1.0, 1.0)
        distance = self._position.norm(dim=-1)
        self.episode_length_buf += 1
        time_outs = self.episode_length_buf >= self.max_episode_length
        self.episode_length_buf[time_outs] = 0
        self._position[time_outs] = 0.0
        extras = {
            "time_outs": time_outs,
            "log": {"/reward/distance": -distance.mean(), "success_rate": (distance < 0.05).float().mean()},
        }
        return self.get_observations(), -distance, time_outs.long(), extras


def _train_cfg() -> dict:
    return {
        "num_steps_per_env": NUM_STEPS_PER_ENV,
        "save_interval": 100,
        "obs_groups": {"actor": ["policy"], "critic": ["policy"]},
        "algorithm": {"class_name": "PPO", "num_learning_epochs": 1, "num_mini_batches": 2},
        "actor": {
            "class_name": "MLPModel",
            "hidden_dims": [8],
            "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": 1.0},
        },
        "critic": {"class_name": "MLPModel", "hidden_dims": [8]},
        "logger": {
            "class_name": "handover.logging:McapLogWriter",
            "env_steps_per_iteration": NUM_ENVS * NUM_STEPS_PER_ENV,
            "run_config": "task: tiny\nseed: 0\n",
        },
    }


def test_on_policy_runner_logs_every_scalar_to_mcap(tmp_path):
    """Run two learning iterations and find losses, perf, training stats and env logs per iteration."""
    torch.manual_seed(0)
    runner = OnPolicyRunner(TinyVecEnv(TinyEnvCfg()), _train_cfg(), log_dir=str(tmp_path), device="cpu")
    runner.learn(num_learning_iterations=2)

    metrics = read_metrics(tmp_path)
    assert {"Loss", "Performance", "Training", "Model", "Optimizer", "Episode"} <= set(metrics)
    for table in metrics.values():
        np.testing.assert_array_equal(table["iteration"], [0, 1])  # RSL-RL counts from 0
        np.testing.assert_array_equal(table["env_steps"], [24, 48])
    assert {"value", "surrogate", "entropy"} <= set(metrics["Loss"])
    assert {"steps_per_second", "collection_time", "learning_time"} <= set(metrics["Performance"])
    assert {"mean_reward", "mean_episode_length"} <= set(metrics["Training"])
    assert {"reward/distance", "success_rate"} <= set(metrics["Episode"])
    assert np.all(metrics["Episode"]["reward/distance"] <= 0.0)

    metadata = read_metadata(tmp_path / "metrics.mcap")
    assert metadata["config"]["yaml"] == "task: tiny\nseed: 0\n"
    assert metadata["versions"]["rsl-rl-lib"] == "6.1.0"
    assert json.loads(metadata["rsl_rl_config"]["env_cfg"]) == {"episode_length": 4}
    assert json.loads(metadata["rsl_rl_config"]["train_cfg"])["num_steps_per_env"] == NUM_STEPS_PER_ENV


def test_interrupted_runner_finishes_the_file(tmp_path):
    """Ctrl-C in the second rollout: RSL-RL aborts the writer, which finishes the file with iteration 0."""
    env = TinyVecEnv(TinyEnvCfg(), interrupt_at_step=NUM_STEPS_PER_ENV + 2)
    runner = OnPolicyRunner(env, _train_cfg(), log_dir=str(tmp_path), device="cpu")
    with pytest.raises(KeyboardInterrupt):
        runner.learn(num_learning_iterations=5)
    with (tmp_path / "metrics.mcap").open("rb") as stream:
        assert make_reader(stream).get_summary() is not None
    np.testing.assert_array_equal(read_metrics(tmp_path)["Loss"]["iteration"], [0])
