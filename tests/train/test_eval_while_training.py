"""``eval``: every checkpoint of ``python -m handover.train`` evaluated on held-out episodes of the real env (CPU)."""

from __future__ import annotations

import math

import pytest
import torch

from handover.evaluation import EVAL_OUTCOMES, EVAL_SPEED
from handover.logging import read_metrics
from handover.runner import settle_sim
from handover.runner.checkpoints import read_checkpoint
from handover.train import held_out_evaluation

from ._helpers import check_ok, checkpoint_files, compose_train, run_app

REAL = ["sim=cpu", "num_envs=2", "agent.num_steps_per_env=4", "task.episode_length=8", "task.bank_size=64"]
"""The real env, 2 worlds, 8-step episodes."""
EVAL = ["eval.episodes=3", "eval.max_worlds=2"]
"""3 held-out episodes per object in 2 worlds (quotas 2 and 1)."""


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The same 2-iteration two-object run with and without the evaluation, a checkpoint per iteration."""
    root = tmp_path_factory.mktemp("eval_while_training")
    common = [*REAL, "objects=[prism,cylinder]", "max_iterations=2", "save_interval=1"]
    check_ok(run_app(*common, *EVAL, f"hydra.run.dir={root / 'with'}", timeout=900))
    check_ok(run_app(*common, f"hydra.run.dir={root / 'without'}", timeout=900))
    return root / "with", root / "without"


@pytest.mark.slow
def test_every_checkpoint_holds_its_evaluation_and_the_metrics_its_curve(runs):
    run_dir, _ = runs
    names = [f"{obj}/{field}" for obj in ("prism", "cylinder") for field in (*EVAL_OUTCOMES, EVAL_SPEED)]
    for name in checkpoint_files(run_dir):
        results = read_checkpoint(run_dir / name)["infos"]["eval"]
        assert list(results) == names
        for obj in ("prism", "cylinder"):
            success, ind, total = (results[f"{obj}/{outcome}"] for outcome in EVAL_OUTCOMES)
            # fractions of 3 episodes
            assert all(round(3 * value, 9) in (0, 1, 2, 3) for value in (success, ind, total))
            assert total == pytest.approx(success + ind)
            speed = results[f"{obj}/{EVAL_SPEED}"]  # over the §9 successes, indeterminations included
            assert speed >= 0 if total > 0 else math.isnan(speed)
    curve = read_metrics(run_dir)["Eval"]
    assert list(curve["iteration"]) == [0, 1] and list(curve["env_steps"]) == [16, 32]
    assert set(names) <= set(curve)
    log = (run_dir / "train.log").read_text()
    assert "3 held-out episodes (seed 1000) of prism, cylinder in 2 worlds each" in log
    assert "evaluation at iteration 1" in log


@pytest.mark.slow
def test_the_evaluation_leaves_training_unchanged(runs):
    """It draws no random number the run draws and moves no normaliser: the same weights with and without it."""
    with_eval, without = (read_checkpoint(run / "model_1.pt") for run in runs)
    for key in ("actor_state_dict", "critic_state_dict"):
        assert with_eval[key].keys() == without[key].keys()
        for name, tensor in with_eval[key].items():
            torch.testing.assert_close(tensor, without[key][name], rtol=0, atol=0, msg=f"{key} {name}")
    assert "eval" not in without["infos"]


@pytest.mark.slow
def test_the_checkpoint_a_time_budget_stops_at_is_evaluated_too(tmp_path):
    run_dir = tmp_path / "run"
    check_ok(run_app(*REAL, *EVAL, "max_iterations=50", "save_interval=100", "time_budget_s=0",
                     f"hydra.run.dir={run_dir}", timeout=900))  # fmt: skip
    assert checkpoint_files(run_dir) == ["model_0.pt"]
    expected = [f"prism/{field}" for field in (*EVAL_OUTCOMES, EVAL_SPEED)]
    assert list(read_checkpoint(run_dir / "model_0.pt")["infos"]["eval"]) == expected
    assert list(read_metrics(run_dir)["Eval"]["iteration"]) == [0]


@pytest.mark.slow
def test_the_evaluation_envs_hold_the_seed_the_world_count_and_the_whole_giver_box():
    cfg = compose_train(*REAL, *EVAL, "objects=[prism,short_cylinder]", "curriculum=giver_box", "eval.seed=7")
    settle_sim(cfg)
    evaluation = held_out_evaluation(cfg)
    assert list(evaluation.envs) == ["prism", "short_cylinder"]
    for name, env in evaluation.envs.items():
        assert (env.cfg.object.name, env.cfg.seed, env.num_envs) == (name, 7, 2)
        assert env.cfg.curriculum.name == "none" and env.curriculum_level == 1.0
    assert cfg.curriculum.name == "giver_box" and cfg.seed == 0, "the run's own config is left as it was"


def test_no_evaluation_by_default():
    cfg = compose_train(*REAL)
    assert cfg.eval.episodes == 0 and held_out_evaluation(cfg) is None


@pytest.mark.parametrize("override", ["eval.episodes=-1", "eval.max_worlds=0"])
def test_a_bad_evaluation_size_is_refused_before_anything_is_written(tmp_path, override):
    run_dir = tmp_path / "run"
    result = run_app(*REAL, "eval.episodes=3", override, f"hydra.run.dir={run_dir}")
    assert result.returncode != 0
    assert override in result.stderr and "must be >=" in result.stderr
    assert checkpoint_files(run_dir) == [] and not (run_dir / "metrics.mcap").exists()
