"""``python -m handover.bench env`` on CPU: one row per case, random actions and the agent's actor."""

from __future__ import annotations

import json

import pytest
from hydra.errors import ConfigCompositionException

from handover.bench.__main__ import main


@pytest.mark.slow
def test_env_bench_rows_for_random_and_policy_actions(tmp_path, capsys):
    rows = {}
    for policy in ("random", "mlp"):
        out = tmp_path / f"{policy}.json"
        main(["env", "--sim", "cpu", "--world-counts", "2", "--steps", "3", "--warmup", "1", "--graph", "on",
              "--bank-size", "64", "--policy", policy, "--output", str(out), "sim.solver.njmax=256"])  # fmt: skip
        (rows[policy],) = json.loads(out.read_text())
    printed = capsys.readouterr().out
    for policy, row in rows.items():
        assert f"policy={policy}" in printed
        assert row["policy"] == policy and row["worlds"] == 2 and row["graph"] is True and row["finite"] is True
        assert row["env_steps_per_s"] > 0 and row["bank_accepted"] > 0
        assert {"build_s", "first_step_s", "warm_build_s"} <= set(row)
        assert row["overrides"] == ["sim.solver.njmax=256"] and row["njmax"] == 256 and row["nconmax"] == 120
        # the held object touches the giver's hand in every world: contacts and their constraint rows
        assert row["contact_capacity"] == 2 * 120
        assert 0 < row["contacts_peak"] <= row["contact_capacity"]
        assert 0 < row["constraint_rows_peak"] <= 256


def test_unknown_policy_fails_with_the_choices(capsys):
    with pytest.raises(SystemExit):
        main(["env", "--policy", "scripted"])
    assert "invalid choice: 'scripted' (choose from 'random', 'mlp')" in capsys.readouterr().err


def test_bad_override_names_the_key(capsys):
    with pytest.raises(ConfigCompositionException, match="njmaxx"):
        main(["env", "sim.solver.njmaxx=5", "--sim", "cpu", "--world-counts", "2"])
