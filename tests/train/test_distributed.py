"""``torchrun --nproc_per_node=2 -m handover.train`` on CPU (gloo) with the fake env.

The app runs through :mod:`tests.train.rank_dump`, which saves every rank's final actor, seeds and
observations; the ranks must end with the same policy, rank 0's checkpoint, after different
experience, and only rank 0 may write a run dir.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import torch

from handover.logging import read_metrics
from handover.runner import latest_checkpoint, read_checkpoint

from ._helpers import METRIC_CHANNELS, NUM_ENVS, NUM_STEPS_PER_ENV, TINY, app_command, app_env, check_ok

WORLD_SIZE = 2


def _torchrun(cwd: Path, dump_dir: Path, *overrides: str) -> dict[int, dict]:
    """Train on 2 CPU ranks from ``cwd``; return each rank's dump by rank."""
    dump_dir.mkdir()
    command = [
        *(sys.executable, "-m", "torch.distributed.run", "--standalone", f"--nproc_per_node={WORLD_SIZE}"),
        *("-m", "tests.train.rank_dump", *TINY, *overrides),
    ]
    env = {**app_env(), "RANK_DUMP_DIR": str(dump_dir)}
    check_ok(subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=300))
    return {rank: torch.load(dump_dir / f"rank{rank}.pt", weights_only=True) for rank in range(WORLD_SIZE)}


def _only_run_dir(cwd: Path) -> Path:
    """The one run dir under ``cwd`` (``outputs/<date>/<time>``); nothing else was written there."""
    assert [path.name for path in cwd.iterdir()] == ["outputs"]
    run_dirs = list(cwd.glob("outputs/*/*"))
    assert len(run_dirs) == 1, run_dirs
    return run_dirs[0]


def _assert_same_policy(dumps: dict[int, dict], checkpoint: dict) -> None:
    """Weights and normaliser bit-identical on both ranks and in rank 0's checkpoint; experience differs."""
    for rank in range(WORLD_SIZE):
        torch.testing.assert_close(dumps[rank]["actor"], checkpoint["actor_state_dict"], rtol=0, atol=0)
    assert not torch.equal(dumps[0]["observations"], dumps[1]["observations"])


@pytest.fixture(scope="module")
def distributed_run(tmp_path_factory):
    """3 iterations on 2 ranks, a checkpoint after each, from an empty working dir."""
    cwd = tmp_path_factory.mktemp("cwd")
    dumps = _torchrun(cwd, tmp_path_factory.mktemp("dumps") / "run", "max_iterations=3", "save_interval=1")
    return _only_run_dir(cwd), dumps


def test_ranks_end_with_the_same_policy_after_different_seeds(distributed_run):
    run_dir, dumps = distributed_run
    _assert_same_policy(dumps, read_checkpoint(run_dir / "model_2.pt"))
    assert [(dumps[rank]["env_seed"], dumps[rank]["torch_seed"]) for rank in range(WORLD_SIZE)] == [(0, 0), (1, 1)]


def test_only_rank_0_writes_the_run_dir_and_counts_all_ranks_steps(distributed_run):
    """One run dir with one metrics file; env steps are those of both ranks, also in the log."""
    run_dir, _ = distributed_run
    assert sorted(path.name for path in run_dir.iterdir()) == [
        ".hydra",
        "git",
        "metrics.mcap",
        "model_0.pt",
        "model_1.pt",
        "model_2.pt",
        "train.log",
    ]
    steps = WORLD_SIZE * NUM_ENVS * NUM_STEPS_PER_ENV
    metrics = read_metrics(run_dir)
    for channel in METRIC_CHANNELS:
        assert metrics[channel]["env_steps"].tolist() == [steps, 2 * steps, 3 * steps]
    log = (run_dir / "train.log").read_text()
    assert log.count("training 2 ranks x 4 worlds on cpu") == 1
    assert [log.count(f"it {it}/2 | {(it + 1) * steps} env steps") for it in range(3)] == [1, 1, 1]


def test_resume_with_a_time_budget_stops_all_ranks_together(distributed_run, tmp_path):
    """A zero budget: rank 0's clock stops both ranks after the first resumed iteration, no deadlock."""
    old_dir, _ = distributed_run
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    dumps = _torchrun(cwd, tmp_path / "dumps", f"resume={old_dir}", "max_iterations=50", "time_budget_s=0")
    run_dir = _only_run_dir(cwd)
    checkpoint = read_checkpoint(latest_checkpoint(run_dir))
    assert checkpoint["iter"] == 3
    _assert_same_policy(dumps, checkpoint)
    assert "time budget used up after iteration 3" in (run_dir / "train.log").read_text()


def test_multirun_under_torchrun_is_refused(tmp_path):
    """With torchrun's WORLD_SIZE set, ``-m`` fails at once with a message, before Hydra makes a sweep dir."""
    result = subprocess.run(
        app_command("-m", "seed=0,1", *TINY),
        cwd=tmp_path,
        env={**app_env(), "WORLD_SIZE": "2", "RANK": "0", "LOCAL_RANK": "0"},
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 1
    assert "no multirun (-m)" in result.stderr
    assert list(tmp_path.iterdir()) == []
