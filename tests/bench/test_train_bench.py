"""``python -m handover.bench train`` on CPU: PPO iterations of the real env, timed, nothing written."""

from __future__ import annotations

import json

import pytest
import torch

from handover.bench.__main__ import main
from handover.sim.config import compose_config
from handover.task.env import POLICY_OBS_DIM
from tests.evaluation.test_evaluate_app import _save_checkpoint


@pytest.mark.slow
def test_train_bench_times_iterations_and_writes_no_run_dir(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # a run dir or checkpoint would land here
    out = tmp_path / "train.json"
    main(["train", "--sim", "cpu", "--world-counts", "2", "3", "--iterations", "2", "--warmup", "1",
          "--bank-size", "64", "--output", str(out), "agent.num_steps_per_env=4"])  # fmt: skip
    first, second = json.loads(out.read_text())
    assert [first["worlds"], second["worlds"]] == [2, 3]
    assert [first["env_steps_per_iteration"], second["env_steps_per_iteration"]] == [8, 12]
    for row in (first, second):
        assert row["iterations"] == 2 and row["overrides"] == ["agent.num_steps_per_env=4"]
        assert row["env_steps_per_s"] > 0 and row["collection_s"] > 0 and row["learning_s"] > 0
        # one iteration's wall time holds its collection and its learning
        busy_s = row["collection_s"] + row["learning_s"]
        assert row["env_steps_per_s"] <= row["env_steps_per_iteration"] / busy_s * 1.5
    # start_s spans the build and the first iteration (each rounded to 0.01 s)
    assert first["start_s"] >= first["build_s"] + first["first_iteration_s"] - 0.02 and "start_s" not in second
    assert "worlds=3 agent=default" in capsys.readouterr().out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["train.json"]
    assert first["checkpoint"] is None and first["checkpoint_iteration"] is None


@pytest.mark.slow
def test_train_bench_goes_on_from_a_checkpoint(tmp_path):
    """``--checkpoint`` (a run dir: its latest) starts the runner where that run stopped."""
    checkpoint = tmp_path / "model_7.pt"
    _save_checkpoint(compose_config(["sim=cpu"]), {"policy": POLICY_OBS_DIM}, checkpoint)
    data = torch.load(checkpoint, weights_only=True)
    data["iter"] = 7
    torch.save(data, checkpoint)
    out = tmp_path / "train.json"
    main(["train", "--sim", "cpu", "--world-counts", "2", "--iterations", "1", "--warmup", "1", "--bank-size", "64",
          "--checkpoint", str(tmp_path), "--output", str(out), "agent.num_steps_per_env=4"])  # fmt: skip
    (row,) = json.loads(out.read_text())
    assert row["checkpoint"] == str(checkpoint) and row["checkpoint_iteration"] == 7
    assert row["iterations"] == 1 and row["env_steps_per_s"] > 0


def test_missing_checkpoint_is_refused_before_any_env_is_built(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"model_9\.pt: no such run directory or checkpoint file"):
        main(["train", "--sim", "cpu", "--checkpoint", str(tmp_path / "model_9.pt")])
    with pytest.raises(FileNotFoundError, match=r"no model_<iteration>\.pt checkpoint in"):
        main(["train", "--sim", "cpu", "--checkpoint", str(tmp_path)])


@pytest.mark.parametrize("flag", ["--warmup", "--iterations"])
def test_untimed_first_iteration_is_required(flag):
    with pytest.raises(ValueError, match=rf"{flag} 0\b.*must be at least 1"):
        main(["train", "--sim", "cpu", "--world-counts", "2", flag, "0"])
