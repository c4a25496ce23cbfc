"""``python -m handover.bench env`` on CPU: one row per case, random actions and the agent's actor."""

from __future__ import annotations

import argparse
import json

import pytest
import torch
from hydra.errors import ConfigCompositionException
from tensordict import TensorDict

from handover.bench.__main__ import main
from handover.sim.config import compose_config
from handover.task.env import POLICY_OBS_DIM
from tests.evaluation.test_evaluate_app import _ObsOnlyEnv, _save_checkpoint


@pytest.mark.slow
def test_env_bench_rows_for_random_fresh_and_trained_actions(tmp_path, capsys):
    checkpoint = tmp_path / "model_0.pt"
    _save_checkpoint(compose_config(["sim=cpu"]), {"policy": POLICY_OBS_DIM}, checkpoint)
    rows = {}
    for case, policy in [("random", ["--policy", "random"]), ("fresh", ["--policy", "mlp"]),
                         ("trained", ["--policy", "mlp", "--checkpoint", str(tmp_path)])]:  # fmt: skip
        out = tmp_path / f"{case}.json"
        main(["env", "--sim", "cpu", "--world-counts", "2", "--steps", "3", "--warmup", "1", "--graph", "on",
              "--bank-size", "64", *policy, "--output", str(out), "sim.solver.njmax=256"])  # fmt: skip
        (rows[case],) = json.loads(out.read_text())
    printed = capsys.readouterr().out
    assert rows["trained"]["checkpoint"] == str(checkpoint)  # the run dir's latest
    assert rows["random"]["checkpoint"] is None and rows["fresh"]["checkpoint"] is None
    for row in rows.values():
        assert f"policy={row['policy']}" in printed
        assert row["worlds"] == 2 and row["graph"] is True and row["finite"] is True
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


def test_checkpoint_actor_is_the_one_that_acts(tmp_path):
    """``--checkpoint`` loads the trained actor: one whose last layer gives 0.3 whatever it sees acts 0.3
    everywhere, which a fresh actor does not."""
    from handover.bench.env import _policy

    cfg, env = compose_config(["sim=cpu"]), _ObsOnlyEnv({"policy": POLICY_OBS_DIM})
    checkpoint = tmp_path / "model_0.pt"
    _save_checkpoint(cfg, {"policy": POLICY_OBS_DIM}, checkpoint)
    data = torch.load(checkpoint, weights_only=True)
    weights = [k for k in data["actor_state_dict"] if k.startswith("mlp.") and k.endswith(".weight")]
    last = max(weights, key=lambda k: int(k.split(".")[1]))  # mlp.<layer>.weight
    data["actor_state_dict"][last].zero_()
    data["actor_state_dict"][last.replace("weight", "bias")].fill_(0.3)
    torch.save(data, checkpoint)
    obs = TensorDict({"policy": torch.randn(2, POLICY_OBS_DIM, generator=torch.Generator().manual_seed(0))},
                     batch_size=[2])  # fmt: skip
    with torch.inference_mode():
        trained = _policy(argparse.Namespace(policy="mlp", checkpoint=checkpoint), cfg, env)(obs)
        fresh = _policy(argparse.Namespace(policy="mlp", checkpoint=None), cfg, env)(obs)
    assert torch.allclose(trained, torch.full((2, env.num_actions), 0.3))
    assert not torch.allclose(fresh, trained)


def test_checkpoint_needs_the_actor_policy_and_a_checkpoint_there(tmp_path):
    """Refused before any env is built."""
    with pytest.raises(ValueError, match=r"--checkpoint .* needs --policy mlp, not --policy random"):
        main(["env", "--sim", "cpu", "--checkpoint", str(tmp_path)])
    with pytest.raises(FileNotFoundError, match=r"model_9\.pt: no such run directory or checkpoint file"):
        main(["env", "--sim", "cpu", "--policy", "mlp", "--checkpoint", str(tmp_path / "model_9.pt")])
    with pytest.raises(FileNotFoundError, match=r"no model_<iteration>\.pt checkpoint in"):
        main(["env", "--sim", "cpu", "--policy", "mlp", "--checkpoint", str(tmp_path)])
