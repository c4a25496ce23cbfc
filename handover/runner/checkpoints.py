"""Checkpoint files of a run: names, safe writing and reading, shape checks, and RNG states.

A checkpoint is RSL-RL 6.1.0's dict (``actor_state_dict``, ``critic_state_dict``,
``optimizer_state_dict``, ``iter``, ``infos``); ``infos["rng"]`` holds the torch, CUDA, NumPy and
Python RNG states at the time of saving, ``infos["env_steps"]`` the env steps collected by then.
Everything in it is a tensor or a plain Python value, so it loads with
``torch.load(..., weights_only=True)``.
"""

from __future__ import annotations

import os
import random
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import torch

CHECKPOINT_FILE = re.compile(r"model_(\d+)\.pt")
"""``model_<iteration>.pt``: the state after learning iteration ``<iteration>`` (0-based)."""


class CheckpointMismatchError(ValueError):
    """A checkpoint's tensors do not fit the configured model (other observation or layer sizes)."""


def checkpoint_name(iteration: int) -> str:
    """Return the file name of the checkpoint after learning iteration ``iteration``."""
    return f"model_{iteration}.pt"


def latest_checkpoint(run_dir: str | Path) -> Path:
    """Return the ``model_<it>.pt`` of ``run_dir`` with the highest iteration.

    Raises:
        FileNotFoundError: ``run_dir`` holds no checkpoint.
    """
    found = [(int(m.group(1)), p) for p in Path(run_dir).iterdir() if (m := CHECKPOINT_FILE.fullmatch(p.name))]
    if not found:
        raise FileNotFoundError(f"no model_<iteration>.pt checkpoint in {run_dir}")
    return max(found)[1]


def resolve_checkpoint(path: str | Path) -> Path:
    """Return the checkpoint that ``resume=<path>`` (or ``checkpoint=<path>``) means: the file itself, or a
    run dir's latest.

    Raises:
        FileNotFoundError: Nothing at ``path``, or a directory without checkpoints.
    """
    path = Path(path)
    if path.is_dir():
        return latest_checkpoint(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such run directory or checkpoint file")
    return path


def write_checkpoint(data: Mapping[str, Any], path: str | Path) -> None:
    """Write ``data`` to ``path`` atomically (temporary file, then rename); never overwrite.

    A run killed while saving leaves its previous checkpoints intact and at most a ``*.tmp`` file.

    Raises:
        FileExistsError: ``path`` exists; it is left untouched.
    """
    path = Path(path)
    if path.exists():
        raise FileExistsError(f"refusing to overwrite the checkpoint {path}")
    temporary = path.with_name(path.name + ".tmp")
    torch.save(dict(data), temporary)
    os.replace(temporary, path)


def read_checkpoint(path: str | Path, map_location: str | torch.device | None = None) -> dict[str, Any]:
    """Load a checkpoint with ``weights_only=True`` (no arbitrary unpickling)."""
    return torch.load(path, map_location=map_location, weights_only=True)


def check_state_shapes(name: str, checkpoint: Mapping[str, torch.Tensor], model: torch.nn.Module) -> None:
    """Raise :class:`CheckpointMismatchError` naming every tensor whose shape or presence differs.

    Args:
        name: The model's name in messages (``actor``, ``critic``).
        checkpoint: The state dict from the checkpoint.
        model: The configured model.
    """
    expected = model.state_dict()
    problems = [
        f"{name}.{key}: checkpoint {tuple(checkpoint[key].shape)}, model {tuple(value.shape)}"
        for key, value in expected.items()
        if key in checkpoint and checkpoint[key].shape != value.shape
    ]
    problems += [f"{name}.{key}: missing in the checkpoint" for key in expected.keys() - checkpoint.keys()]
    problems += [f"{name}.{key}: not in the model" for key in checkpoint.keys() - expected.keys()]
    if problems:
        raise CheckpointMismatchError(
            "the checkpoint does not fit the configured model (another observation size, action size "
            "or network?); resume with the env and agent config it was trained with:\n  " + "\n  ".join(problems)
        )


def rng_state() -> dict[str, Any]:
    """Return the torch (CPU and CUDA), NumPy and Python RNG states as weights-only-loadable data."""
    numpy_state = np.random.get_state(legacy=False)
    return {
        "torch": torch.get_rng_state(),
        "cuda": torch.cuda.get_rng_state_all() if torch.cuda.is_available() else [],
        "numpy": {
            "key": torch.from_numpy(numpy_state["state"]["key"].astype(np.int64)),
            "pos": int(numpy_state["state"]["pos"]),
            "has_gauss": int(numpy_state["has_gauss"]),
            "gauss": float(numpy_state["gauss"]),
        },
        "python": random.getstate(),
    }


def set_rng_state(state: Mapping[str, Any]) -> None:
    """Restore what :func:`rng_state` returned (CUDA states only where CUDA devices are present)."""
    torch.set_rng_state(state["torch"].cpu())
    if state["cuda"] and torch.cuda.is_available():  # a resume on fewer GPUs restores the first ones
        torch.cuda.set_rng_state_all([s.cpu() for s in state["cuda"][: torch.cuda.device_count()]])
    numpy = state["numpy"]
    np.random.set_state(
        {
            "bit_generator": "MT19937",
            "state": {"key": numpy["key"].cpu().numpy().astype(np.uint32), "pos": numpy["pos"]},
            "has_gauss": numpy["has_gauss"],
            "gauss": numpy["gauss"],
        }
    )
    version, internal, gauss = state["python"]
    random.setstate((version, tuple(internal), gauss))
