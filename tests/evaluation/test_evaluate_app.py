"""``python -m handover.evaluate`` on the real env (CPU): the scripted receiver end to end, and a refused checkpoint."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig, OmegaConf
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from handover.logging import read_metadata, read_tables

REPO_DIR = Path(__file__).resolve().parents[2]
SMALL = ["sim=cpu", "episodes=4", "task.episode_length=40", "task.bank_size=64"]
"""4 worlds, 40-step episodes (all time out): the cheapest real evaluation."""


def compose_evaluate(*overrides: str) -> DictConfig:
    with initialize_config_dir(config_dir=str(REPO_DIR / "conf"), version_base="1.3"):
        return compose("evaluate", overrides=list(overrides))


@pytest.mark.slow
def test_scripted_evaluation_writes_readable_results(tmp_path):
    run_dir = tmp_path / "run"
    env = {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": str(REPO_DIR)}
    result = subprocess.run([sys.executable, "-m", "handover.evaluate", "policy=scripted", *SMALL,
                             f"hydra.run.dir={run_dir}"], cwd=REPO_DIR, env=env, capture_output=True, text=True,
                            timeout=600)  # fmt: skip
    assert result.returncode == 0, result.stderr[-4000:]
    assert "| total_success |" in result.stdout and "snatch_speed = 1.0" in result.stdout

    summary = json.loads((run_dir / "eval.json").read_text())
    assert summary["episodes"] == 4
    outcomes = summary["outcomes"]
    assert sum(outcomes[name]["count"] for name in ("success", "indetermination", "fail")) == 4
    assert all(0.0 <= row["ci95_percent"][0] <= row["percent"] <= row["ci95_percent"][1] <= 100.0
               for row in outcomes.values())  # fmt: skip
    assert summary["thresholds"] == {"interpenetration_speed": 0.5, "snatch_speed": 1.0, "contact_force": 0.0}
    assert summary["config"]["policy"] == "scripted" and summary["config"]["episode_length"] == 40
    # 40 steps are too short for a handover: every world times out at its last step
    assert summary["endings"] == {"timeout": 4}
    assert "| fail | 4 | 100.0 |" in (run_dir / "eval.md").read_text()

    tables = read_tables(run_dir / "eval.mcap")
    episodes, distances = tables["episodes"], tables["distances"]
    assert list(episodes["world"]) == [0, 1, 2, 3] and list(episodes["outcome"]) == ["fail"] * 4
    assert list(episodes["length"]) == [40] * 4
    assert (episodes["max_speed_touching_giver"] >= 0).all() and (episodes["overflow_steps"] == 0).all()
    # one row per step before the ending one, each with every world's distances
    assert list(distances["step"]) == list(range(39))
    assert all(list(worlds) == [0, 1, 2, 3] for worlds in distances["world"])
    assert all(len(d) == 4 and min(d) > 0 for d in distances["d"])
    assert "versions" in read_metadata(run_dir / "eval.mcap")


class _ObsOnlyEnv(VecEnv):
    """Just enough of a VecEnv to build a runner (and save its untrained checkpoint) for ``obs_dim`` observations."""

    def __init__(self, obs_dim: int):
        self.num_envs, self.num_actions, self.max_episode_length, self.device = 2, 9, 8, "cpu"
        self.episode_length_buf = torch.zeros(2, dtype=torch.long)
        self.obs_dim, self.cfg = obs_dim, {}

    def get_observations(self):
        return TensorDict({"policy": torch.zeros(2, self.obs_dim)}, batch_size=[2])

    def step(self, actions):
        raise NotImplementedError


def _save_checkpoint(cfg: DictConfig, obs_dim: int, path: Path) -> None:
    from handover.runner import HandoverRunner, runner_config

    train_cfg = runner_config(OmegaConf.create({"agent": cfg.agent, "save_interval": 1}),
                              env_steps_per_iteration=16, metrics_file="unused.mcap")  # fmt: skip
    HandoverRunner(_ObsOnlyEnv(obs_dim), train_cfg, None, "cpu").save(str(path))


@pytest.mark.slow
def test_fitting_checkpoint_is_evaluated(tmp_path):
    from handover.evaluate import run_evaluation

    cfg = compose_evaluate(*SMALL, f"checkpoint={tmp_path}")  # a run dir: its latest model_<it>.pt
    _save_checkpoint(cfg, 17, tmp_path / "model_0.pt")
    summary = run_evaluation(cfg, tmp_path)
    assert summary["episodes"] == 4 and summary["config"]["policy"] == "checkpoint"
    assert (tmp_path / "eval.json").exists() and (tmp_path / "eval.md").exists()
    assert len(read_tables(tmp_path / "eval.mcap")["episodes"]["world"]) == 4


@pytest.mark.slow
def test_checkpoint_of_another_observation_size_is_refused(tmp_path):
    from handover.evaluate import run_evaluation
    from handover.runner import CheckpointMismatchError

    cfg = compose_evaluate(*SMALL, f"checkpoint={tmp_path / 'model_0.pt'}")
    _save_checkpoint(cfg, 5, tmp_path / "model_0.pt")
    mismatch = r"actor\.mlp\.0\.weight: checkpoint \(\d+, 5\), model \(\d+, 17\)"
    with pytest.raises(CheckpointMismatchError, match=mismatch):
        run_evaluation(cfg, tmp_path)
    assert not (tmp_path / "eval.json").exists()
