"""``handover.tables``: two small real runs (untrained checkpoints, CPU) evaluated into the paper's tables."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from handover.logging import McapMetricsWriter
from handover.sim.config import compose_config
from handover.tables import merge_tables, run_tables, write_tables
from handover.task.env import POLICY_OBS_DIM
from tests.evaluation.test_evaluate_app import REPO_DIR, _save_checkpoint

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


def _summary(success: float, indetermination: float, episodes: int = 10) -> dict:
    """A cell as ``tables.json`` holds it (the outcome fields ``markdown_tables`` reads)."""
    total = success + indetermination
    outcomes = {"success": {"percent": success}, "indetermination": {"percent": indetermination},
                "total_success": {"percent": total, "ci95_percent": [total / 2, (100 + total) / 2]},
                "fail": {"percent": 100 - total}}  # fmt: skip
    return {"episodes": episodes, "outcomes": outcomes, "endings": {"success": round(success * episodes / 100)}}


def _tables_dir(path: Path, run_name: str, reward: str, success: float, thresholds: dict) -> Path:
    runs = [{"name": run_name, "dir": f"/runs/{run_name}", "reward": reward}]
    cells = [{"run": run_name, "object": "prism", "perturbation": "none", "eval_dir": f"{run_name}/prism-none",
              **_summary(success, 10.0)}]  # fmt: skip
    write_tables(path, runs, cells, thresholds)
    return path


def test_merge_joins_tables_of_separate_calls(tmp_path):
    thresholds = {"success_translation": 0.05}
    a = _tables_dir(tmp_path / "a", "0_dq_s0", "dq", 80.0, thresholds)
    b = _tables_dir(tmp_path / "b", "0_euler_s0", "euler", 30.0, thresholds)
    out = tmp_path / "joined"
    document = merge_tables([a, b], out)

    assert [r["name"] for r in document["runs"]] == ["0_dq_s0", "0_euler_s0"]
    assert document["merged_from"] == [str(a), str(b)]
    assert [(out / c["eval_dir"]).resolve() for c in document["cells"]] == [a / "0_dq_s0/prism-none",
                                                                           b / "0_euler_s0/prism-none"]
    table = (out / "tables.md").read_text()
    assert "| DQ 0_dq_s0 (n = 10) | 80.0 | 10.0 | 90.0 (45.0-95.0) | 10.0 |" in table
    assert "| EULER 0_euler_s0 (n = 10) | 30.0 | 10.0 | 40.0 (20.0-70.0) | 60.0 |" in table
    assert table.index("DQ (paper)") < table.index("DQ 0_dq_s0") < table.index("EULER (paper)")
    written = json.loads((out / "tables.json").read_text())
    assert written["cells"] == document["cells"] and written["paper"]["none"]["dq"]["prism"] == [59, 32, 91, 9]


def test_merge_refuses_what_it_cannot_join_and_writes_nothing(tmp_path):
    a = _tables_dir(tmp_path / "a", "0_dq_s0", "dq", 80.0, {"success_translation": 0.05})
    other = _tables_dir(tmp_path / "b", "0_dq_s0", "dq", 70.0, {"success_translation": 0.05})
    strict = _tables_dir(tmp_path / "c", "0_dq_s1", "dq", 70.0, {"success_translation": 0.02})
    out = tmp_path / "joined"
    with pytest.raises(ValueError, match=r"run names repeat .*0_dq_s0, 0_dq_s0"):
        merge_tables([a, other], out)
    with pytest.raises(ValueError, match=r"thresholds \{'success_translation': 0.02\} differ"):
        merge_tables([a, strict], out)
    with pytest.raises(ValueError, match="not a tables dir"):
        merge_tables([a, tmp_path], out)
    with pytest.raises(ValueError, match="at least one tables dir"):
        merge_tables([], out)
    assert not out.exists()
    before = (a / "tables.md").read_text()
    with pytest.raises(FileExistsError, match=r"tables\.md exists"):
        merge_tables([other], a)
    assert (a / "tables.md").read_text() == before
    command = [sys.executable, "-m", "handover.tables", f"merge=[{a}]", f"runs=[{tmp_path}]",
               f"hydra.run.dir={out}"]  # fmt: skip
    result = subprocess.run(command, cwd=REPO_DIR, capture_output=True, text=True, timeout=120)
    assert result.returncode != 0 and "not both" in result.stderr and not (out / "tables.md").exists()
