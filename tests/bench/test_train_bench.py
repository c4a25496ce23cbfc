"""``python -m handover.bench train`` on CPU: PPO iterations of the real env, timed, nothing written."""

from __future__ import annotations

import json

import pytest

from handover.bench.__main__ import main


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


@pytest.mark.parametrize("flag", ["--warmup", "--iterations"])
def test_untimed_first_iteration_is_required(flag):
    with pytest.raises(ValueError, match=rf"{flag} 0\b.*must be at least 1"):
        main(["train", "--sim", "cpu", "--world-counts", "2", flag, "0"])
