"""Env configs from ``conf/`` for the task tests (CPU sim, small reset banks)."""

from __future__ import annotations

from pathlib import Path

import yaml

CONF = Path(__file__).resolve().parents[2] / "conf"


def _group(group: str, name: str) -> dict:
    return yaml.safe_load((CONF / group / f"{name}.yaml").read_text())


def env_cfg(*, num_envs: int = 4, perturbation: str = "none", seed: int = 0, sim: str = "cpu", **task) -> dict:
    """A composed config as ``conf/train.yaml`` gives it (CPU sim by default), with ``task`` overrides."""
    return {
        "sim": {**_group("sim", sim), "num_envs": num_envs},
        "scene": _group("scene", "default"),
        "object": _group("object", "prism"),
        "reward": _group("reward", "dq"),
        "perturbation": _group("perturbation", perturbation),
        "task": {**_group("task", "default"), "bank_size": 128, **task},
        "seed": seed,
    }
