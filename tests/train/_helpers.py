"""Run ``python -m handover.train`` in a subprocess, or compose its config in-process, with tiny settings."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from omegaconf import DictConfig

from handover.sim.config import compose_config

REPO_DIR = Path(__file__).resolve().parents[2]
CONF_DIR = REPO_DIR / "conf"
FAKE_ENV = "env_factory=tests.train.fake_env:make_env"
NUM_ENVS = 4
NUM_STEPS_PER_ENV = 4
TINY = [FAKE_ENV, "sim=cpu", f"num_envs={NUM_ENVS}", f"agent.num_steps_per_env={NUM_STEPS_PER_ENV}"]
"""Overrides for the cheapest run: the fake env, 4 worlds on CPU, 4 steps per iteration."""
RUNNER_CHANNELS = {"Loss", "Performance", "Model", "Optimizer", "Value", "Update"}
"""Channels RSL-RL and the runner (``Value``, ``Update``) fill in every iteration, whatever the env (``Training``
needs a finished episode)."""
METRIC_CHANNELS = RUNNER_CHANNELS | {"Episode"}
"""Channels of every iteration with the fake env, which logs ``extras["log"]`` at every step."""


def app_env(*first_on_path: Path) -> dict[str, str]:
    """Environment of the app subprocess: one torch thread (2 shared CI cores), repo importable (after
    ``first_on_path``, whose packages shadow installed ones)."""
    path = os.pathsep.join(str(folder) for folder in (*first_on_path, REPO_DIR))
    return {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": path}


def app_command(*overrides: str) -> list[str]:
    return [sys.executable, "-m", "handover.train", *overrides]


def run_app(
    *overrides: str, timeout: float = 300, first_on_path: tuple[Path, ...] = ()
) -> subprocess.CompletedProcess:
    """Run the app to completion from the repo root; returns the finished process (not checked)."""
    command, env = app_command(*overrides), app_env(*first_on_path)
    return subprocess.run(command, cwd=REPO_DIR, env=env, capture_output=True, text=True, timeout=timeout)


def check_ok(result: subprocess.CompletedProcess) -> subprocess.CompletedProcess:
    assert result.returncode == 0, f"exit code {result.returncode}\n{result.stderr[-4000:]}"
    return result


def compose_train(*overrides: str) -> DictConfig:
    """The app's composed config for ``overrides``, as Hydra gives it to ``handover.train.train``."""
    return compose_config(overrides)


def assert_iterations(table: dict[str, np.ndarray], iterations: list[int]) -> None:
    """The channel's rows are exactly ``iterations``, with the env-step count of a tiny run."""
    np.testing.assert_array_equal(table["iteration"], iterations)
    np.testing.assert_array_equal(table["env_steps"], (np.array(iterations) + 1) * NUM_ENVS * NUM_STEPS_PER_ENV)


def checkpoint_files(run_dir: Path) -> list[str]:
    return sorted(path.name for path in run_dir.glob("model_*.pt"))
