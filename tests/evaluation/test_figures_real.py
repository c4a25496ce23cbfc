"""``handover.report`` on small real runs: a real training run gives Fig. 5, a real scripted evaluation with
full-length episodes gives Fig. 7 the approach distances of its handovers."""

import json

import pytest

from handover.report import write_figures
from handover.sim.config import compose_config
from tests.evaluation.test_report import png_size
from tests.train._helpers import check_ok, run_app


@pytest.mark.slow
def test_figures_from_a_real_training_run_and_a_real_evaluation(tmp_path):
    from handover.evaluate import run_evaluation

    train_dir, eval_dir = tmp_path / "train", tmp_path / "eval"
    check_ok(run_app("sim=cpu", "num_envs=2", "agent.num_steps_per_env=4", "task.episode_length=4",
                     "task.bank_size=64", "max_iterations=3", f"hydra.run.dir={train_dir}", timeout=900))  # fmt: skip
    cfg = compose_config(["policy=scripted", "sim=cpu", "episodes=4", "task.bank_size=64"], "evaluate")
    summary = run_evaluation(cfg, eval_dir)
    handovers = summary["outcomes"]["total_success"]["count"]
    assert handovers >= 1  # the scripted receiver hands the prism over in about 80 % of its episodes

    panels = write_figures([train_dir, eval_dir], tmp_path / "figures")
    assert panels["reward_curves.png"] == ["DQ"]
    assert [title.split(" (")[0] for title in panels["distance_minimisation.png"]] == [
        "DQ: global", "DQ: translation", "DQ: rotation"]  # fmt: skip
    assert png_size(tmp_path / "figures" / "reward_curves.png")[0] > 0
    assert png_size(tmp_path / "figures" / "distance_minimisation.png") == (13.5 * 120, 3.2 * 120)
    reduction = json.loads((tmp_path / "figures" / "distance_minimisation.json").read_text())["relative_reduction"]
    assert reduction["dq"]["episodes"] == handovers
    # the hand frame starts 0.28 m from the grasp frame and closes on it before the grasp holds
    assert reduction["dq"]["translation"] > 0.5
