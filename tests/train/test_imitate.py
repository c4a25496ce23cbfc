"""``python -m handover.imitate``: the return targets against a float64 reference, the fit, and the app on
the real env (CPU) up to a PPO run that starts from its checkpoint."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from rsl_rl.models import MLPModel
from tensordict import TensorDict

from handover.imitate import Rollout, collect, discounted_returns, fit, merged, run_imitation
from handover.logging import read_metrics
from handover.runner import acting_runner
from handover.runner.checkpoints import read_checkpoint
from handover.sim.config import compose_config
from handover.task import make_env

from ._helpers import check_ok, checkpoint_files, run_app

GAMMA = 0.9


def returns_reference(rewards: np.ndarray, dones: np.ndarray, gamma: float) -> tuple[np.ndarray, np.ndarray]:
    """Per world and step: sum of gamma^k r_{t+k} up to the episode's last step (float64), and whether it ended."""
    steps, worlds = rewards.shape
    returns, finished = np.zeros((steps, worlds)), np.zeros((steps, worlds), dtype=bool)
    for w in range(worlds):
        for t in range(steps):
            total, k = 0.0, t
            while k < steps:
                total += gamma ** (k - t) * rewards[k, w]
                if dones[k, w]:
                    finished[t, w] = True
                    break
                k += 1
            returns[t, w] = total
    return returns, finished


def test_discounted_returns_match_a_float64_reference():
    rng = np.random.default_rng(0)
    rewards = rng.normal(size=(60, 7))
    dones = rng.random((60, 7)) < 0.1
    dones[:, 0] = False  # a world whose one episode never ends
    returns, finished = discounted_returns(torch.tensor(rewards, dtype=torch.float32),
                                           torch.tensor(dones, dtype=torch.long), GAMMA)  # fmt: skip
    expected, expected_finished = returns_reference(rewards, dones, GAMMA)
    np.testing.assert_allclose(returns.numpy(), expected, rtol=1e-5, atol=1e-5)
    np.testing.assert_array_equal(finished.numpy(), expected_finished)
    assert not finished[:, 0].any()


def test_discounted_returns_restart_after_an_episode_end():
    rewards = torch.tensor([[1.0], [2.0], [4.0], [8.0]])
    dones = torch.tensor([[0], [1], [0], [0]])
    returns, finished = discounted_returns(rewards, dones, 0.5)
    assert returns.flatten().tolist() == [2.0, 2.0, 8.0, 8.0]  # 1 + 0.5 * 2; then 4 + 0.5 * 8 (truncated)
    assert finished.flatten().tolist() == [True, True, False, False]


def test_fit_brings_a_model_close_to_its_targets():
    generator = torch.Generator().manual_seed(0)
    obs = TensorDict({"policy": torch.randn(2048, 5, generator=generator)}, batch_size=[2048])
    targets = torch.tanh(obs["policy"] @ torch.randn(5, 3, generator=generator))
    model = MLPModel(obs, {"actor": ["policy"]}, "actor", 3, hidden_dims=[64, 64], obs_normalization=True,
                     distribution_cfg={"class_name": "GaussianDistribution", "init_std": 0.3})  # fmt: skip
    std_before = model.distribution.std_param.detach().clone()
    before = torch.nn.functional.mse_loss(model(obs), targets).item()
    loss = fit(model, obs, targets, steps=300, mini_batch_size=256, learning_rate=3e-3, generator=generator)
    after = torch.nn.functional.mse_loss(model(obs), targets).item()
    assert after < before / 20 and loss == pytest.approx(after, rel=0.5)
    assert torch.equal(model.distribution.std_param, std_before), "the fit must leave the action std alone"


def rollout(samples: int, value: float, rates: dict) -> Rollout:
    return Rollout(obs=TensorDict({"policy": torch.full((samples, 2), value)}, batch_size=[samples]),
                   labels=torch.full((samples, 9), value), returns=torch.full((samples,), value),
                   finished=torch.ones(samples, dtype=torch.bool), rates=rates)  # fmt: skip


def test_merged_keeps_every_sample_and_weights_rates_by_episodes():
    a = rollout(3, 1.0, {"success": 1.0, "drop": 0.0, "episodes": 1})
    b = rollout(5, 2.0, {"success": 0.25, "drop": 0.5, "episodes": 4})
    both = merged([a, b])
    assert both.obs["policy"][:, 0].tolist() == [1.0] * 3 + [2.0] * 5
    assert both.labels.shape == (8, 9) and both.returns.tolist() == [1.0] * 3 + [2.0] * 5
    assert both.rates == {"success": pytest.approx(0.4), "drop": pytest.approx(0.4), "episodes": 5}


WORLDS, STEPS, EPISODE = 4, 45, 40
INIT_STD = 0.2
"""The actor's std asked for (not the preset's, so the test sees that this one is saved and trained on)."""
SMALL = ["sim=cpu", f"num_envs={WORLDS}", "rounds=2", f"steps_per_round={STEPS}", "fit_steps=20",
         f"task.episode_length={EPISODE}", "task.bank_size=64",
         f"agent.actor.distribution_cfg.init_std={INIT_STD}"]  # fmt: skip
"""Two rounds of 45 steps in 4 worlds with 40-step episodes: every world ends one episode per round."""


@pytest.fixture(scope="module")
def imitation_run(tmp_path_factory):
    run_dir = tmp_path_factory.mktemp("imitate") / "run"
    summary = run_imitation(compose_config(SMALL, "imitate"), run_dir)
    return run_dir, summary


@pytest.mark.slow
def test_imitation_writes_a_checkpoint_before_any_ppo_iteration(imitation_run):
    run_dir, summary = imitation_run
    assert json.loads((run_dir / "imitation.json").read_text()) == summary
    assert [r["acting"] for r in summary["rounds"]] == ["scripted", "actor"]
    for r in summary["rounds"]:
        assert r["samples"] == WORLDS * STEPS and r["episodes"] >= WORLDS
        assert 0.0 <= r["success"] + r["drop"] + r["timeout"] <= 1.0
        assert np.isfinite(r["actor_loss"]) and np.isfinite(r["critic_loss"])

    checkpoint = read_checkpoint(run_dir / "imitation.pt")
    assert checkpoint["iter"] is None and checkpoint["infos"]["env_steps"] == 0
    actor = checkpoint["actor_state_dict"]
    assert int(actor["obs_normalizer.count"]) == 2 * WORLDS * STEPS  # both rounds' observations
    assert torch.allclose(actor["distribution.std_param"], torch.full((9,), INIT_STD))


@pytest.mark.slow
def test_imitation_checkpoint_loads_for_evaluation(imitation_run):
    run_dir, _ = imitation_run
    cfg = compose_config(["sim=cpu", "sim.num_envs=2", "task.bank_size=64"], "evaluate")
    runner = acting_runner(cfg.agent, make_env(cfg), "cpu")
    runner.load(str(run_dir / "imitation.pt"))
    assert runner.current_learning_iteration is None
    assert torch.allclose(runner.alg.get_policy().distribution.std_param, torch.full((9,), INIT_STD))


@pytest.mark.slow
def test_imitation_refuses_a_dir_that_holds_its_files(imitation_run):
    run_dir, _ = imitation_run
    before = {name: (run_dir / name).read_bytes() for name in ("imitation.pt", "imitation.json")}
    with pytest.raises(FileExistsError, match=r"already holds imitation\.pt, imitation\.json"):
        run_imitation(compose_config(SMALL, "imitate"), run_dir)
    assert {name: (run_dir / name).read_bytes() for name in before} == before


@pytest.mark.slow
def test_imitation_of_several_objects_fits_one_actor_to_all(tmp_path):
    cfg = compose_config([*SMALL, "rounds=1", "objects=[prism,short_cylinder]"], "imitate")
    summary = run_imitation(cfg, tmp_path / "run")
    (first,) = summary["rounds"]
    assert summary["objects"] == ["prism", "short_cylinder"]
    assert first["samples"] == 2 * WORLDS * STEPS
    assert set(first["by_object"]) == {"prism", "short_cylinder"}
    assert first["episodes"] == sum(r["episodes"] for r in first["by_object"].values()) >= 2 * WORLDS
    actor = read_checkpoint(tmp_path / "run" / "imitation.pt")["actor_state_dict"]
    assert int(actor["obs_normalizer.count"]) == 2 * WORLDS * STEPS


@pytest.mark.slow
def test_the_expert_labels_from_exact_values_under_observation_noise():
    """Twin envs but for obs_noise=sensor, both run by a recording expert: it sees the same exact values
    in both, while the noisy rollout stores (for the actor) values that differ from them."""
    seen, rollouts = {}, {}
    for noise in ("none", "sensor"):
        env = make_env(compose_config(["sim=cpu", "sim.num_envs=2", "task.bank_size=64", f"obs_noise={noise}"]))
        seen[noise] = []

        def expert(values, inputs=seen[noise]):
            inputs.append(values.clone())
            return torch.zeros(values.shape[0], 9)

        rollouts[noise] = collect(env, expert, None, steps=3, gamma=GAMMA)
    assert all(torch.equal(a, b) for a, b in zip(seen["none"], seen["sensor"], strict=True))
    labelled = torch.cat(seen["none"])
    assert torch.equal(rollouts["none"].obs["policy"], labelled)
    error = (rollouts["sensor"].obs["policy"] - labelled)[:, :3].abs()  # tool position, std 2 mm in sensor
    assert (error > 0).all() and (error < 0.01).all()


@pytest.mark.parametrize("key", ["rounds", "steps_per_round", "fit_steps", "mini_batch_size"])
def test_imitation_refuses_a_count_below_one(key, tmp_path):
    with pytest.raises(ValueError, match=f"{key}=0 must be >= 1"):
        run_imitation(compose_config([*SMALL, f"{key}=0"], "imitate"), tmp_path / "run")
    assert not (tmp_path / "run").exists()


@pytest.mark.slow
def test_ppo_starts_from_the_imitation_at_iteration_zero(imitation_run, tmp_path):
    run_dir, _ = imitation_run
    train_dir = tmp_path / "train"
    check_ok(run_app("sim=cpu", "num_envs=2", "agent.num_steps_per_env=4", "task.bank_size=64", "max_iterations=1",
                     "agent.algorithm.schedule=fixed", "agent.algorithm.learning_rate=3e-4",
                     f"resume={run_dir / 'imitation.pt'}", f"hydra.run.dir={train_dir}", timeout=900))  # fmt: skip
    assert checkpoint_files(train_dir) == ["model_0.pt"]
    assert f"resumed from {run_dir / 'imitation.pt'} (no iteration yet)" in (train_dir / "train.log").read_text()
    assert list(read_metrics(train_dir)["Loss"]["env_steps"]) == [8]
    std = read_checkpoint(train_dir / "model_0.pt")["actor_state_dict"]["distribution.std_param"]
    assert torch.allclose(std, torch.full((9,), INIT_STD), atol=0.05), "PPO goes on from the imitation's std"
    optimizer = read_checkpoint(train_dir / "model_0.pt")["optimizer_state_dict"]
    (learning_rate,) = {group["lr"] for group in optimizer["param_groups"]}
    assert learning_rate == pytest.approx(3e-4), "the configured rate, not the one imitation.pt was written with"
