"""``python -m handover.train`` with the real ``handover.task.make_env``: 2 worlds, 2 iterations on CPU,
with the beyond-paper options on (observation noise, the giver-box curriculum)."""

from __future__ import annotations

import pytest

from handover.logging import read_metrics
from handover.runner.checkpoints import read_checkpoint

from ._helpers import RUNNER_CHANNELS, check_ok, checkpoint_files, run_app

NUM_ENVS = 2
NUM_STEPS_PER_ENV = 4


@pytest.mark.slow
def test_trains_the_handover_env(tmp_path):
    """Two iterations with 4-step episodes: checkpoints with the curriculum level, metrics of every iteration."""
    run_dir = tmp_path / "run"
    result = check_ok(
        run_app(
            "sim=cpu",
            f"num_envs={NUM_ENVS}",
            f"agent.num_steps_per_env={NUM_STEPS_PER_ENV}",
            "task.episode_length=4",  # episodes end within an iteration
            "task.bank_size=64",
            "max_iterations=2",
            "obs_noise=sensor",
            # the level grows at every log read (one per iteration): 0.1, then 0.6, then 1
            "curriculum=giver_box",
            "curriculum.step=0.5",
            "curriculum.success_threshold=0.0",
            "curriculum.min_episodes=1",
            f"hydra.run.dir={run_dir}",
            timeout=900,
        )
    )
    assert checkpoint_files(run_dir) == ["model_0.pt", "model_1.pt"]
    metrics = read_metrics(run_dir)
    channels = RUNNER_CHANNELS | {"Training"}
    assert channels <= set(metrics)
    for channel in channels:
        assert list(metrics[channel]["iteration"]) == [0, 1]
        assert list(metrics[channel]["env_steps"]) == [8, 16]
    assert list(metrics["Training"]["mean_episode_length"]) == [4.0, 4.0]
    assert list(metrics["Episode"]["curriculum/level"]) == pytest.approx([0.6, 1.0])  # logged as float32
    levels = [read_checkpoint(run_dir / name)["infos"]["env"]["curriculum_level"] for name in checkpoint_files(run_dir)]
    assert levels == [0.6, 1.0]
    assert "it 1/1 | 16 env steps" in (run_dir / "train.log").read_text(), result.stderr[-2000:]


@pytest.mark.slow
def test_trains_several_objects_as_one_batch(tmp_path):
    """objects=[...]: every object's worlds in the batch, each object's episode statistics of its own."""
    run_dir = tmp_path / "run"
    check_ok(
        run_app(
            "sim=cpu",
            f"num_envs={NUM_ENVS}",
            "objects=[prism,cylinder]",
            f"agent.num_steps_per_env={NUM_STEPS_PER_ENV}",
            "task.episode_length=4",
            "task.bank_size=64",
            "max_iterations=1",
            f"hydra.run.dir={run_dir}",
            timeout=900,
        )
    )
    metrics = read_metrics(run_dir)
    assert list(metrics["Performance"]["env_steps"]) == [2 * NUM_ENVS * NUM_STEPS_PER_ENV]
    episode = metrics["Episode"]
    for name in ("prism", "cylinder"):
        assert episode[f"{name}/episode/timeout"][0] == pytest.approx(1.0), "4-step episodes all time out"
    assert episode["episode/timeout"][0] == pytest.approx(1.0)
    assert "training 4 worlds" in (run_dir / "train.log").read_text()


@pytest.mark.slow
def test_trains_beside_the_scripted_expert(tmp_path):
    """expert.coef: the scripted receiver labels every rollout state of the real env; its term is logged
    (``Loss/expert``, ``Expert/weight`` decaying) and the checkpoint counts the updates."""
    run_dir = tmp_path / "run"
    check_ok(
        run_app(
            "sim=cpu",
            f"num_envs={NUM_ENVS}",
            f"agent.num_steps_per_env={NUM_STEPS_PER_ENV}",
            "task.bank_size=64",
            "max_iterations=2",
            "expert.coef=0.1",
            "expert.decay=0.5",
            f"hydra.run.dir={run_dir}",
            timeout=900,
        )
    )
    metrics = read_metrics(run_dir)
    assert list(metrics["Expert"]["weight"]) == pytest.approx([0.1, 0.05])
    # a fresh actor (std 1): -log pi >= 4.5 log(2 pi) = 8.3 over 9 actions, more the farther the expert's actions
    assert all(loss > 8.0 for loss in metrics["Loss"]["expert"])
    assert read_checkpoint(run_dir / "model_1.pt")["expert_updates"] == 2
