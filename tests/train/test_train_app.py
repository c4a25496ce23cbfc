"""``python -m handover.train`` end to end on the fake env: run dirs, checkpoints, resume, budget, signals."""

from __future__ import annotations

import random
import shutil
import signal
import subprocess
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
import torch

from handover.logging import read_metadata, read_metrics
from handover.runner import HandoverRunner, latest_checkpoint, read_checkpoint, runner_config, settle_sim
from handover.runner.checkpoints import write_checkpoint

from . import fake_env
from ._helpers import (
    FAKE_ENV,
    METRIC_CHANNELS,
    REPO_DIR,
    TINY,
    app_command,
    app_env,
    assert_iterations,
    check_ok,
    checkpoint_files,
    compose_train,
    run_app,
)


@pytest.fixture(scope="module")
def trained_run(tmp_path_factory):
    """A finished 3-iteration run with a checkpoint per iteration, shared by the tests below."""
    run_dir = tmp_path_factory.mktemp("train") / "run"
    result = check_ok(run_app(*TINY, "max_iterations=3", "save_interval=1", f"hydra.run.dir={run_dir}"))
    return run_dir, result


def test_run_dir_holds_config_log_metrics_and_checkpoints(trained_run):
    """Find Hydra's config, the log with one progress line per iteration, metrics and checkpoints."""
    run_dir, result = trained_run
    assert (run_dir / ".hydra" / "config.yaml").is_file()
    assert checkpoint_files(run_dir) == ["model_0.pt", "model_1.pt", "model_2.pt"]
    log = (run_dir / "train.log").read_text()
    assert [f"it {it}/2 | {(it + 1) * 16} env steps" in log for it in range(3)] == [True] * 3
    assert "success 0." in log and "ETA" in log
    assert "Learning iteration" not in result.stdout  # RSL-RL's block is replaced by the line

    metrics = read_metrics(run_dir)
    assert METRIC_CHANNELS <= set(metrics)
    for channel in METRIC_CHANNELS:
        assert_iterations(metrics[channel], [0, 1, 2])
    assert {"reward/distance", "episode/success"} <= set(metrics["Episode"])
    value_fit = metrics["Value"]
    assert np.all(np.isfinite(value_fit["explained_variance"])) and np.all(value_fit["explained_variance"] <= 1)
    assert np.all(value_fit["return_std"] > 0), "the fake env's returns vary"
    assert "seed: 0\n" in read_metadata(run_dir / "metrics.mcap")["config"]["yaml"]


def test_checkpoint_loads_weights_only_with_rng_and_normaliser(trained_run):
    """Load the last checkpoint without unpickling code; it holds the normaliser and RNG states."""
    run_dir, _ = trained_run
    checkpoint = read_checkpoint(latest_checkpoint(run_dir))
    assert checkpoint["iter"] == 2
    assert {"obs_normalizer._mean", "obs_normalizer._std"} <= set(checkpoint["actor_state_dict"])
    assert set(checkpoint["infos"]["rng"]) == {"torch", "cuda", "numpy", "python"}


def test_resume_continues_at_the_next_iteration_in_a_new_run_dir(trained_run, tmp_path):
    """Resume from a run dir: iterations 3.. go to a new run dir; the old one is left as it was."""
    old_dir, _ = trained_run
    old_files = sorted(path.name for path in old_dir.iterdir())
    new_dir = tmp_path / "resumed"
    check_ok(run_app(*TINY, "max_iterations=5", "save_interval=1", f"resume={old_dir}", f"hydra.run.dir={new_dir}"))

    assert checkpoint_files(new_dir) == ["model_3.pt", "model_4.pt"]
    for channel in METRIC_CHANNELS:
        assert_iterations(read_metrics(new_dir)[channel], [3, 4])
    assert f"resumed from {old_dir / 'model_2.pt'} (iteration 2)" in (new_dir / "train.log").read_text()
    assert sorted(path.name for path in old_dir.iterdir()) == old_files


def test_resume_with_another_world_count_counts_env_steps_on_from_the_checkpoint(trained_run, tmp_path):
    """Resuming the 4-world run (16 env steps per iteration) with 8 worlds adds 32 per iteration to
    the 48 the checkpoint collected, in the metrics, the progress line and the new checkpoints."""
    old_dir, _ = trained_run
    assert read_checkpoint(old_dir / "model_2.pt")["infos"]["env_steps"] == 48
    new_dir = tmp_path / "resumed"
    eight_worlds = [override for override in TINY if not override.startswith("num_envs=")] + ["num_envs=8"]
    resume = [f"resume={old_dir}", f"hydra.run.dir={new_dir}"]
    check_ok(run_app(*eight_worlds, "max_iterations=5", "save_interval=1", *resume))

    for channel in METRIC_CHANNELS:
        assert read_metrics(new_dir)[channel]["env_steps"].tolist() == [80, 112]
    assert "it 4/4 | 112 env steps" in (new_dir / "train.log").read_text()
    assert read_checkpoint(new_dir / "model_4.pt")["infos"]["env_steps"] == 112


def test_checkpoint_without_an_env_step_count_assumes_the_same_world_count(trained_run, tmp_path):
    """A checkpoint written before ``infos["env_steps"]`` existed counts (iteration + 1) x this run's steps."""
    run_dir, _ = trained_run
    checkpoint = read_checkpoint(run_dir / "model_1.pt")
    del checkpoint["infos"]["env_steps"]
    write_checkpoint(checkpoint, tmp_path / "old.pt")
    runner = _tiny_runner(tmp_path)
    runner.load(str(tmp_path / "old.pt"))
    assert (runner.cfg["logger"]["resumed_iteration"], runner.cfg["logger"]["resumed_env_steps"]) == (1, 32)


def _tiny_runner(tmp_path, *overrides: str, **runner_options) -> HandoverRunner:
    cfg = compose_train(*TINY, *overrides)
    settle_sim(cfg)
    env = fake_env.make_env(cfg)
    train_cfg = runner_config(cfg, env_steps_per_iteration=16, metrics_file="metrics.mcap")
    return HandoverRunner(env, train_cfg, tmp_path, "cpu", **runner_options)


def _action_std(runner: HandoverRunner) -> torch.Tensor:
    distribution = runner.alg.get_policy().distribution
    if distribution.std_type == "scalar":
        return distribution.std_param.detach()
    return distribution.log_std_param.detach().exp()


@pytest.mark.parametrize("std_type", ["scalar", "log"])
def test_a_warm_start_begins_with_the_configured_action_std(std_type, tmp_path):
    """``warm_start_action_std`` replaces the std a checkpoint saved before any iteration holds (either
    parameterisation) and leaves the rest of the actor as saved."""
    parameterisation = f"agent.actor.distribution_cfg.std_type={std_type}"
    imitation = _tiny_runner(tmp_path / "imitation", parameterisation)
    imitation.save(str(tmp_path / "warm.pt"))  # no iteration yet, as handover.imitate writes it
    saved = read_checkpoint(tmp_path / "warm.pt")
    assert saved["iter"] is None

    runner = _tiny_runner(tmp_path / "ppo", parameterisation, warm_start_action_std=0.02)
    runner.load(str(tmp_path / "warm.pt"))
    actions = runner.env.num_actions
    torch.testing.assert_close(_action_std(runner), torch.full((actions,), 0.02))
    assert not torch.allclose(_action_std(imitation), _action_std(runner))
    loaded = runner.alg.get_policy().state_dict()
    assert same_state(saved["actor_state_dict"], loaded, "mlp")
    assert same_state(saved["actor_state_dict"], loaded, "obs_normalizer")


def test_a_resumed_run_keeps_the_action_std_it_has_learnt(trained_run, tmp_path):
    """A checkpoint of a run that has learned keeps its std: a resume with the warm start's settings goes on."""
    run_dir, _ = trained_run
    runner = _tiny_runner(tmp_path, warm_start_action_std=0.02)
    runner.load(str(run_dir / "model_2.pt"))
    learnt = read_checkpoint(run_dir / "model_2.pt")["actor_state_dict"]["distribution.std_param"]
    torch.testing.assert_close(_action_std(runner), learnt, rtol=0, atol=0)


@pytest.mark.parametrize("bad", [0.0, -0.1, "wide", True])
def test_a_bad_warm_start_action_std_is_refused(bad, tmp_path):
    with pytest.raises(ValueError, match=f"warm_start_action_std={bad!r}: must be a positive number or null"):
        _tiny_runner(tmp_path, warm_start_action_std=bad)


def test_load_restores_optimiser_iteration_and_rng(trained_run, tmp_path):
    """A runner loading model_1.pt has that checkpoint's optimiser, weights, iteration and RNG states."""
    run_dir, _ = trained_run
    checkpoint = read_checkpoint(run_dir / "model_1.pt")
    runner = _tiny_runner(tmp_path)
    runner.load(str(run_dir / "model_1.pt"))

    assert runner.current_learning_iteration == 1
    restored = runner.alg.optimizer.state_dict()
    saved = checkpoint["optimizer_state_dict"]
    assert restored["param_groups"] == saved["param_groups"]
    assert restored["state"].keys() == saved["state"].keys()
    for index, state in saved["state"].items():
        for name, value in state.items():
            torch.testing.assert_close(restored["state"][index][name], value, rtol=0, atol=0)
    torch.testing.assert_close(runner.alg.get_policy().state_dict(), checkpoint["actor_state_dict"], rtol=0, atol=0)
    rng = checkpoint["infos"]["rng"]
    assert torch.equal(torch.get_rng_state(), rng["torch"])
    np.testing.assert_array_equal(np.random.get_state(legacy=False)["state"]["key"], rng["numpy"]["key"].numpy())
    assert random.getstate() == rng["python"]


def test_checkpoint_of_another_observation_size_fails_clearly(trained_run, tmp_path):
    """Resuming a 17-value checkpoint with 20 observations names the mismatching shapes."""
    run_dir, _ = trained_run
    result = run_app(*TINY, "+fake_env.obs_dim=20", f"resume={run_dir}", f"hydra.run.dir={tmp_path / 'run'}")
    assert result.returncode != 0
    assert "does not fit the configured model" in result.stderr
    assert "actor.mlp.0.weight: checkpoint (256, 17), model (256, 20)" in result.stderr


def same_state(a: dict, b: dict, prefix: str = "") -> bool:
    """Whether two state dicts hold equal tensors under the keys that start with ``prefix``."""
    return all(torch.equal(a[key], b[key]) for key in a if key.startswith(prefix))


def test_critic_warmup_holds_the_actor_and_the_learning_rate(tmp_path):
    """With ``critic_warmup_iterations=2`` iterations 0 and 1 change only the critic, at the configured
    learning rate; the actor's observation normaliser is held too. From iteration 2 the actor learns
    and its normaliser updates, and the adaptive schedule is back."""
    run_dir = tmp_path / "run"
    result = check_ok(run_app(*TINY, "max_iterations=4", "save_interval=1", "critic_warmup_iterations=2",
                              f"hydra.run.dir={run_dir}"))  # fmt: skip
    models = [read_checkpoint(run_dir / f"model_{it}.pt") for it in range(4)]
    actors, critics = [m["actor_state_dict"] for m in models], [m["critic_state_dict"] for m in models]
    assert same_state(actors[0], actors[1]), "held: weights, std and normaliser"
    assert not same_state(actors[1], actors[2], "mlp") and not same_state(actors[2], actors[3], "mlp")
    assert not same_state(actors[2], actors[3], "obs_normalizer"), "released: the normaliser learns again"
    assert not same_state(critics[0], critics[1], "mlp") and not same_state(critics[0], critics[1], "obs_normalizer")
    rates = read_metrics(run_dir)["Optimizer"]["learning_rate"]
    configured = compose_train(*TINY).agent.algorithm.learning_rate
    assert rates[:2].tolist() == pytest.approx([configured, configured])
    assert rates[2] != pytest.approx(configured), "the adaptive schedule moves the rate again"
    assert "critic warm-up done after iteration 1" in (run_dir / "train.log").read_text(), result.stderr[-2000:]


def test_value_fit_is_logged_from_the_rollout(tmp_path):
    """The last iteration's ``Value`` metrics are those of the rollout the storage still holds: its return targets
    and the values the critic gave them while collecting, against a float64 NumPy reference."""
    runner = _tiny_runner(tmp_path)
    runner.learn(2)
    returns = runner.alg.storage.returns.numpy().astype(np.float64)
    values = runner.alg.storage.values.numpy().astype(np.float64)
    value_fit = read_metrics(tmp_path)["Value"]
    expected = 1 - np.var(returns - values) / np.var(returns)
    assert value_fit["explained_variance"][-1] == pytest.approx(expected, rel=1e-5)
    assert value_fit["mean_error"][-1] == pytest.approx(np.mean(returns - values), rel=1e-5, abs=1e-6)
    assert value_fit["return_std"][-1] == pytest.approx(returns.std(ddof=1), rel=1e-5)


def test_policy_update_is_logged_from_the_rollout(tmp_path):
    """``Update`` metrics: nothing moves while the critic warms up (the actor held), then the actor's
    log-likelihoods of the rollout's actions change, and the last iteration's metrics are the stored rollout's."""
    runner = _tiny_runner(tmp_path, critic_warmup_iterations=1)
    runner.learn(3)
    update = read_metrics(tmp_path)["Update"]
    assert update["approx_kl"][0] == pytest.approx(0, abs=1e-9) and update["clip_fraction"][0] == 0
    assert all(kl > 1e-6 for kl in update["approx_kl"][1:])
    storage, actor = runner.alg.storage, runner.alg.actor
    with torch.no_grad():
        actor(storage.observations.flatten(0, 1), stochastic_output=True)
        log_ratio = (actor.get_output_log_prob(storage.actions.flatten(0, 1)).double().numpy()
                     - storage.actions_log_prob.flatten().double().numpy())  # fmt: skip
    advantages = storage.advantages.flatten().double().numpy()
    advantages = (advantages - advantages.mean()) / advantages.std(ddof=1)
    assert update["approx_kl"][-1] == pytest.approx(np.mean(np.expm1(log_ratio) - log_ratio), rel=1e-5)
    assert update["surrogate_gain"][-1] == pytest.approx(np.mean(advantages * np.expm1(log_ratio)), rel=1e-5, abs=1e-9)


def test_fixed_actor_normalizer_keeps_the_statistics_it_starts_with(trained_run, tmp_path):
    """``fixed_actor_normalizer=true`` on a resume: the actor's normaliser stays the checkpoint's while its
    weights learn; the critic's normaliser still updates."""
    trained, _ = trained_run
    run_dir = tmp_path / "fixed"
    check_ok(run_app(*TINY, "max_iterations=5", "save_interval=1", "fixed_actor_normalizer=true",
                     f"resume={trained / 'model_2.pt'}", f"hydra.run.dir={run_dir}"))  # fmt: skip
    start = read_checkpoint(trained / "model_2.pt")
    models = [read_checkpoint(run_dir / f"model_{it}.pt") for it in (3, 4)]
    for model in models:
        assert same_state(start["actor_state_dict"], model["actor_state_dict"], "obs_normalizer")
        assert not same_state(start["actor_state_dict"], model["actor_state_dict"], "mlp")
    assert not same_state(start["critic_state_dict"], models[-1]["critic_state_dict"], "obs_normalizer")


def test_negative_critic_warmup_is_refused(tmp_path):
    result = run_app(*TINY, "critic_warmup_iterations=-1", f"hydra.run.dir={tmp_path / 'run'}")
    assert result.returncode != 0 and "critic_warmup_iterations=-1 must be >= 0" in result.stderr


def test_a_non_boolean_fixed_actor_normalizer_is_refused(tmp_path):
    result = run_app(*TINY, "fixed_actor_normalizer=yes_please", f"hydra.run.dir={tmp_path / 'run'}")
    assert result.returncode != 0 and "fixed_actor_normalizer='yes_please': must be true or false" in result.stderr


def test_git_diff_false_stores_no_code_state(tmp_path):
    """By default a run keeps the diffs of this checkout and of RSL-RL's repository (here a copy in a fresh git
    repository, as where pyenv installs it inside its own) in git/ and in its metrics; git_diff=false keeps none."""
    import rsl_rl
    from mcap.reader import make_reader

    def attachments(run_dir):
        with (run_dir / "metrics.mcap").open("rb") as stream:
            return sorted(a.name for a in make_reader(stream).iter_attachments())

    rsl_rl_repo = tmp_path / "rsl_rl_repo"
    shutil.copytree(Path(rsl_rl.__file__).parent, rsl_rl_repo / "rsl_rl")
    git = ["git", "-C", str(rsl_rl_repo), "-c", "user.name=test", "-c", "user.email=test@example.com"]
    subprocess.run(["git", "init", "-q", str(rsl_rl_repo)], check=True)
    subprocess.run([*git, "add", "."], check=True)
    subprocess.run([*git, "commit", "-q", "-m", "a copy of RSL-RL"], check=True)  # RSL-RL skips a repo w/o HEAD
    runs = {}
    for git_diff in ("true", "false"):
        runs[git_diff] = tmp_path / f"run_{git_diff}"
        overrides = (*TINY, "max_iterations=1", f"git_diff={git_diff}", f"hydra.run.dir={runs[git_diff]}")
        check_ok(run_app(*overrides, first_on_path=(rsl_rl_repo,)))
    stored = sorted(f"git/{path.name}" for path in (runs["true"] / "git").iterdir())
    assert stored == sorted(["git/rsl_rl_repo.diff", f"git/{REPO_DIR.name}.diff"])
    assert attachments(runs["true"]) == stored
    assert not any((runs["false"] / "git").iterdir()) and attachments(runs["false"]) == []  # RSL-RL makes the dir
    result = run_app(*TINY, "git_diff=maybe", f"hydra.run.dir={tmp_path / 'bad'}")
    assert result.returncode != 0 and "git_diff='maybe': must be true or false" in result.stderr


def test_checkpoints_are_never_overwritten(tmp_path):
    """Writing a checkpoint over an existing file raises and leaves the file untouched."""
    path = tmp_path / "model_0.pt"
    write_checkpoint({"iter": 0}, path)
    before = path.read_bytes()
    with pytest.raises(FileExistsError, match="refusing to overwrite"):
        write_checkpoint({"iter": 1}, path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["model_0.pt"]


def test_time_budget_stops_cleanly_after_the_iteration_that_exceeds_it(tmp_path):
    """With a zero budget the run ends after iteration 0 with a checkpoint and a finished file."""
    run_dir = tmp_path / "run"
    check_ok(run_app(*TINY, "max_iterations=50", "save_interval=100", "time_budget_s=0", f"hydra.run.dir={run_dir}"))
    assert checkpoint_files(run_dir) == ["model_0.pt"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a TruncatedMcapWarning would mean the file was not finished
        assert_iterations(read_metrics(run_dir)["Loss"], [0])
    assert "time budget used up after iteration 0" in (run_dir / "train.log").read_text()


def test_sigterm_leaves_finished_metrics_and_an_intact_checkpoint(tmp_path):
    """SIGTERM mid-run: exit code 143, a finished metrics file, the last checkpoint loads weights-only."""
    run_dir = tmp_path / "run"
    command = app_command(*TINY, "max_iterations=100000", "save_interval=1", f"hydra.run.dir={run_dir}")
    process = subprocess.Popen(command, cwd=REPO_DIR, env=app_env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while not (run_dir / "model_2.pt").exists() and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        process.send_signal(signal.SIGTERM)
        _, stderr = process.communicate(timeout=60)
    finally:
        process.kill()
    assert process.returncode == 128 + signal.SIGTERM, stderr.decode()[-4000:]

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        iterations = read_metrics(run_dir)["Loss"]["iteration"]
    last = latest_checkpoint(run_dir)
    assert read_checkpoint(last)["iter"] >= 2
    assert iterations[-1] >= read_checkpoint(last)["iter"]


@pytest.mark.parametrize(
    ("override", "choices"), [("reward=quat", ["dq", "euler", "matrix"]), ("object=sphere", ["cylinder", "prism"])]
)
def test_unknown_group_choice_fails_before_any_simulation(tmp_path, override, choices):
    """A mistyped group value exits non-zero with Hydra's list of choices, before any run dir exists."""
    run_dir = tmp_path / "run"
    started = time.monotonic()
    result = run_app(FAKE_ENV, override, f"hydra.run.dir={run_dir}", timeout=60)
    assert result.returncode != 0
    assert time.monotonic() - started < 20  # Hydra alone; the app would import torch and build an env
    assert "Available options" in result.stderr
    assert all(f"\t{choice}\n" in result.stderr for choice in choices), result.stderr
    assert not run_dir.exists()


def test_gpu_preset_falls_back_to_the_cpu_preset_without_cuda(monkeypatch, caplog):
    """sim=gpu on a machine without CUDA: CPU device, the CPU preset's 4 worlds, one log line."""
    import warp as wp

    monkeypatch.setattr(wp, "is_cuda_available", lambda: False)
    cfg = compose_train(FAKE_ENV, "sim=gpu", "num_envs=512")
    with caplog.at_level("WARNING"):
        settle_sim(cfg)
    assert (cfg.sim.device, cfg.sim.num_envs, cfg.num_envs) == ("cpu", 4, 4)
    assert [record.message for record in caplog.records] == [
        "no CUDA device: sim.device=cuda falls back to the CPU preset (sim.device=cpu, num_envs=4)"
    ]


@pytest.mark.parametrize("agent", ["default", "paper"])
def test_agent_presets_build_a_runner(tmp_path, agent):
    """Both agent presets are valid RSL-RL 6.1.0 configs; the paper one is TASK.md §11."""
    runner = _tiny_runner(tmp_path, f"agent={agent}")
    assert runner.alg.num_learning_epochs == {"default": 5, "paper": 20}[agent]
    if agent == "paper":
        cfg = compose_train(FAKE_ENV, "agent=paper")
        assert (cfg.num_envs, cfg.agent.num_steps_per_env, cfg.max_iterations) == (1024, 16, 36621)
        alg = runner.alg
        assert (alg.learning_rate, alg.schedule, alg.use_clipped_value_loss) == (1e-4, "fixed", False)
        assert runner.alg.get_policy().mlp[1].__class__.__name__ == "Tanh"
