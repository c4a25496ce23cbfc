"""``handover.tables``: two small real runs (untrained checkpoints, CPU) evaluated into the paper's tables."""

import json
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from handover.logging import McapMetricsWriter
from handover.sim.config import compose_config
from handover.tables import run_tables
from handover.task.env import POLICY_OBS_DIM
from tests.evaluation.test_evaluate_app import _save_checkpoint

RUN = ["sim=cpu", "task.episode_length=40", "task.bank_size=64"]


def compose_app(name: str, *overrides: str):
    return compose_config(overrides, name)


def make_run(run_dir: Path, reward: str) -> Path:
    """A training run dir as handover.train leaves it: metrics.mcap with the resolved config, a checkpoint."""
    cfg = compose_app("train", *RUN, f"reward={reward}")
    with McapMetricsWriter(run_dir, env_steps_per_iteration=16, run_config=OmegaConf.to_yaml(cfg, resolve=True)) as w:
        w.log_iteration(0, {"Loss/surrogate": 0.1})
    _save_checkpoint(cfg, {"policy": POLICY_OBS_DIM}, run_dir / "model_0.pt")
    return run_dir


@pytest.mark.slow
def test_tables_in_the_papers_layout(tmp_path):
    runs = [make_run(tmp_path / "dq_run", "dq"), make_run(tmp_path / "euler_run", "euler")]
    cfg = compose_app("tables", f"runs=[{runs[0]},{runs[1]}]", "objects=[prism]", "perturbations=[none]",
                      "episodes=3", "sim=cpu")  # fmt: skip
    out = tmp_path / "tables"
    document = run_tables(cfg, out)

    assert [(r["name"], r["reward"]) for r in document["runs"]] == [("0_dq_run", "dq"), ("1_euler_run", "euler")]
    cells = {(c["run"], c["object"], c["perturbation"]): c for c in document["cells"]}
    assert sorted(cells) == [("0_dq_run", "prism", "none"), ("1_euler_run", "prism", "none")]
    for name, cell in cells.items():
        assert cell["episodes"] == 3 and cell["endings"] == {"timeout": 3}  # untrained, 40 steps: the run's task
        summary = json.loads((out / cell["eval_dir"] / "eval.json").read_text())
        assert summary["config"]["reward"] == name[0].split("_")[1] and summary["config"]["episode_length"] == 40
    table = (out / "tables.md").read_text()
    assert "## Table I: prism; perturbation none" in table
    assert "| DQ (paper) | 59 | 32 | 91 | 9 |" in table and "| EULER (paper) | 17 | 66 | 83 | 17 |" in table
    assert "| DQ 0_dq_run (n = 3) | 0.0 | 0.0 | 0.0 (0.0-56.1) | 100.0 |" in table
    # Table III has the paper's numbers and no evaluation of ours (no moving_giver cell asked)
    assert "| DQ (paper) | 46 | 35 | 81 | 19 | 55 | 26 | 81 | 19 | 37 | 34 | 71 | 29 | 12 | 65 | 77 | 23 |" in table
    assert "| EULER 1_euler_run (n = —) | " + " | ".join(["—"] * 16) + " |" in table
    assert json.loads((out / "tables.json").read_text())["paper"]["none"]["dq"]["prism"] == [59, 32, 91, 9]
    with pytest.raises(FileExistsError, match=r"tables\.md exists"):
        run_tables(cfg, out)


def test_bad_inputs_are_refused_before_any_evaluation(tmp_path):
    run = make_run(tmp_path / "run", "dq")
    cfg = compose_app("tables", f"runs=[{run}]", "objects=[prism,sphere]", "sim=cpu")
    with pytest.raises(ValueError, match="object 'sphere' is not one of cylinder, prism, short_cylinder, short_prism"):
        run_tables(cfg, tmp_path / "out")
    cfg = compose_app("tables", f"runs=[{tmp_path}]", "sim=cpu")
    with pytest.raises(ValueError, match="not a training run dir"):
        run_tables(cfg, tmp_path / "out")
    assert not (tmp_path / "out").exists()
