"""``python -m handover.report``: reward curves per reward type from real metrics MCAP files."""

import json
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from handover.logging import McapFile, McapMetricsWriter
from handover.report import (
    approach,
    band,
    distance_figure,
    episode_distances,
    held_out_curves,
    held_out_figure,
    held_out_table,
    reward_curve,
    reward_figure,
    reward_type,
    training_config,
    variant_labels,
)

REPO_DIR = Path(__file__).resolve().parents[2]


def write_run(run_dir: Path, distance: str, seed: int, iterations: int = 20, evaluated=(), config_extra="") -> None:
    """Metrics of a run; ``evaluated`` objects get an ``Eval`` row every 5 iterations (its checkpoints'), total
    success ``it / 100`` (an indetermination fraction beside it, which the curves leave out). ``config_extra``:
    YAML lines appended to its config (top-level keys other than ``seed`` and ``reward``)."""
    config = f"seed: {seed}\nreward:\n  distance: {distance}\n{config_extra}"
    with McapMetricsWriter(run_dir, env_steps_per_iteration=64, run_config=config) as writer:
        for it in range(iterations):
            scalars = {"Loss/surrogate": 0.1}
            if it >= 2:  # no finished episode in the first iterations: no Training channel row
                scalars["Training/mean_reward"] = it + seed + (5.0 if distance == "euler" else 0.0)
            if it % 5 == 0:
                for name in evaluated:
                    scalars |= {f"Eval/{name}/total_success": it / 100, f"Eval/{name}/indetermination": 0.01}
            writer.log_iteration(it, scalars)


@pytest.fixture
def runs(tmp_path) -> list[Path]:
    dirs = [tmp_path / name for name in ("dq0", "dq1", "euler0")]
    for run_dir, (distance, seed) in zip(dirs, [("dq", 0), ("dq", 1), ("euler", 0)], strict=True):
        write_run(run_dir, distance, seed)
    return dirs


def test_curves_and_band(runs):
    assert [reward_type(training_config(r)) for r in runs] == ["dq", "dq", "euler"]
    steps, reward = reward_curve(runs[1])
    np.testing.assert_array_equal(steps, (np.arange(2, 20) + 1) * 64)
    np.testing.assert_array_equal(reward, np.arange(2, 20) + 1)
    grid, mean, low, high = band([reward_curve(runs[0]), reward_curve(runs[1])])
    assert grid[0] == 3 * 64 and grid[-1] == 20 * 64
    np.testing.assert_allclose(high - low, 1.0)
    np.testing.assert_allclose(mean, (low + high) / 2)


def test_one_panel_per_reward_type(runs):
    fig = reward_figure(runs)
    assert [ax.get_title() for ax in fig.axes] == ["DQ", "EULER"]
    assert len(fig.axes[0].collections) == 1  # the band


def test_variant_labels_name_what_differs_but_bookkeeping():
    configs = [{"seed": 0, "resume": None, "task": {"bank_size": 8}},
               {"seed": 1, "resume": "/r", "task": {"bank_size": 8}}]
    assert variant_labels(configs) == ["", ""]
    configs[1]["task"]["bank_size"] = 16
    assert variant_labels(configs) == ["task.bank_size=8", "task.bank_size=16"]
    configs[1]["seed"], configs[1]["task"]["episode_length"] = 0, 50  # a setting only one config has
    assert variant_labels(configs) == ["task.bank_size=8\ntask.episode_length=None",
                                       "task.bank_size=16\ntask.episode_length=50"]


def test_runs_differing_in_more_than_bookkeeping_are_not_pooled_as_seeds(tmp_path):
    # seeds 0 and 1 of one experiment, and a run that also counts successes as timeouts (and was resumed)
    dirs = [tmp_path / name for name in ("dq0", "dq1", "dq_counted")]
    settings = zip(dirs, (0, 1, 2), ("false", "false", "true"), ("null", "/a", "/b"), strict=True)
    for run_dir, seed, counted, resume in settings:
        extra = f"task:\n  success_counts_as_timeout: {counted}\nresume: {resume}\n"
        write_run(run_dir, "dq", seed, config_extra=extra)
    (dq,) = reward_figure(dirs).axes
    assert sorted(line.get_label() for line in dq.get_lines()) == [
        "task.success_counts_as_timeout=False\nmean of 2 seed(s)",
        "task.success_counts_as_timeout=True\nmean of 1 seed(s)"]  # fmt: skip
    assert len(dq.collections) == 2  # a band per variant
    pooled, counted_curve = sorted(dq.get_lines(), key=lambda line: line.get_label())
    steps = pooled.get_xdata()  # reward it + seed at env steps (it + 1) * 64
    np.testing.assert_allclose(pooled.get_ydata(), steps / 64 - 1 + 0.5)
    np.testing.assert_allclose(counted_curve.get_ydata(), counted_curve.get_xdata() / 64 - 1 + 2)


def test_held_out_curves_per_object(tmp_path):
    both, prism_only, none = tmp_path / "both", tmp_path / "prism_only", tmp_path / "none"
    write_run(both, "dq", 0, evaluated=("prism", "cylinder"))
    write_run(prism_only, "dq", 1, evaluated=("prism",))
    write_run(none, "dq", 2)
    steps, total = held_out_curves(both)["cylinder"]
    np.testing.assert_array_equal(steps, (np.array([0, 5, 10, 15]) + 1) * 64)
    np.testing.assert_allclose(total, [0.0, 0.05, 0.10, 0.15])
    assert list(held_out_curves(both)) == ["prism", "cylinder"] and held_out_curves(none) == {}
    fig = held_out_figure({run: held_out_curves(run) for run in (prism_only, both)})
    assert [ax.get_title() for ax in fig.axes] == ["prism", "cylinder"]
    assert [len(ax.lines) for ax in fig.axes] == [2, 1]


def png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def write_eval(path: Path, distance: str, rotation_end: float, handed_over: bool = True) -> None:
    """An eval.mcap as handover.evaluate writes it: two successes whose hand rotation goes 1 -> rotation_end
    and hand translation 0.5 -> 0.25 from reset to the grasp (steps 8 and 18 of 11 and 21), then both rise
    (the carry: not Fig. 7's); one fail, also grasped (step 2 of 5, rotation 1 -> 0: not Fig. 7's unless
    grasped episodes are asked for). ``handed_over=False``: the two successes are fails as well."""
    first, second = ("success", "indetermination") if handed_over else ("fail", "fail")
    episodes = [{"world": 0, "episode": 0, "outcome": first}, {"world": 0, "episode": 1, "outcome": "fail"},
                {"world": 1, "episode": 0, "outcome": second}]  # fmt: skip
    lengths, ends = {(0, 0): 11, (0, 1): 5, (1, 0): 21}, {(0, 0): rotation_end, (0, 1): 0.0, (1, 0): rotation_end}
    rows, start = [], {(0, 0): 0, (0, 1): 11, (1, 0): 0}
    for step in range(21):
        live = [(w, k) for (w, k), n in lengths.items() if start[(w, k)] <= step < start[(w, k)] + n]
        t = [step - start[key] for key in live]
        grasp = [lengths[key] - 3 for key in live]
        rot = [1.0 + (ends[key] - 1.0) * ti / g if ti <= g else 2.0 for key, ti, g in zip(live, t, grasp, strict=True)]
        translation = [0.5 * (1 - ti / (2 * g)) if ti <= g else 0.5 for ti, g in zip(t, grasp, strict=True)]
        rows.append({"step": step, "world": [w for w, _ in live], "episode": [k for _, k in live], "t": t,
                     "grasped": [ti >= g for ti, g in zip(t, grasp, strict=True)],
                     "hand_total": [tr + r for tr, r in zip(translation, rot, strict=True)],
                     "hand_translation": translation, "hand_rotation": rot, "target_total": [3.0] * len(t),
                     "target_translation": [1.0] * len(t), "target_rotation": [2.0] * len(t)})  # fmt: skip
    metadata = {"config": {"yaml": f"reward:\n  distance: {distance}\n"}}
    with McapFile(path, metadata=metadata) as mcap:
        mcap.write_rows("episodes", episodes)
        mcap.write_rows("distances", rows)


@pytest.fixture
def evals(tmp_path) -> Path:
    root = tmp_path / "tables"
    write_eval(root / "0_dq" / "prism-none" / "eval.mcap", "dq", rotation_end=0.5)
    write_eval(root / "1_euler" / "prism-none" / "eval.mcap", "euler", rotation_end=1.2)
    return root


def test_distance_minimisation_per_reward_type(evals):
    series = episode_distances(evals / "0_dq" / "prism-none" / "eval.mcap")
    assert sorted(series) == [(0, 0), (1, 0)] and [len(series[k]) for k in sorted(series)] == [11, 21]
    np.testing.assert_allclose(series[(1, 0)][[0, 18, -1], 2], [1.0, 0.5, 2.0])
    assert len(approach(series[(1, 0)])) == 19 and approach(series[(1, 0)])[-1, 3] == 1  # up to the grasp
    target = episode_distances(evals / "0_dq" / "prism-none" / "eval.mcap", frame="target")
    np.testing.assert_allclose(target[(0, 0)][:, :3], [[3.0, 1.0, 2.0]] * 11)
    fig, reductions = distance_figure(sorted(evals.rglob("eval.mcap")))
    assert reductions["dq"]["rotation"] == pytest.approx(0.5) and reductions["dq"]["episodes"] == 2
    assert reductions["euler"]["rotation"] == pytest.approx(-0.2)  # increased, as the paper's EULER agent
    assert reductions["dq"]["translation"] == pytest.approx(0.5)  # 0.5 -> 0.25 at the grasp
    titles = [ax.get_title() for ax in fig.axes]
    assert titles == ["DQ: global", "DQ: translation (-50 %)", "DQ: rotation (-50 %)",
                      "EULER: global", "EULER: translation (-50 %)", "EULER: rotation (+20 %)"]  # fmt: skip


def test_agents_that_hand_nothing_over(evals, caplog):
    write_eval(evals / "2_matrix" / "prism-none" / "eval.mcap", "matrix", rotation_end=0.8, handed_over=False)
    files = sorted(evals.rglob("eval.mcap"))
    fig, reductions = distance_figure(files)  # the paper's selection: MATRIX has no success, so no row
    assert reductions["matrix"] == {"episodes": 0} and "leaves out MATRIX" in caplog.text
    assert [ax.get_title() for ax in fig.axes][::3] == ["DQ: global", "EULER: global"]
    fig, reductions = distance_figure(files, episodes="grasped")  # every grasped episode, the fail's too
    assert [reductions[name]["episodes"] for name in ("dq", "euler", "matrix")] == [3, 3, 3]
    assert reductions["dq"]["rotation"] == pytest.approx((0.5 + 0.5 + 1.0) / 3)
    assert reductions["matrix"]["rotation"] == pytest.approx((0.2 + 0.2 + 1.0) / 3)
    assert len(fig.axes) == 9
    with pytest.raises(ValueError, match=r"no successful episode .* in the 1 evaluations \(reward types matrix\)"):
        distance_figure(files[-1:])


def test_held_out_table_rows_mean_and_best(tmp_path):
    """A row per evaluated checkpoint with each object's total success and indetermination in %, their mean, and
    the checkpoint of the highest mean: here iteration 5 of 0, 5, 10, not the last one."""
    run = tmp_path / "run"
    config = "seed: 0\nreward:\n  distance: dq\neval:\n  episodes: 256\n  seed: 1000\n"
    totals = {0: (0.5, 0.7), 5: (0.9, 0.8), 10: (0.6, 0.9)}  # prism, cylinder
    with McapMetricsWriter(run, env_steps_per_iteration=100_000, run_config=config) as writer:
        for it in range(11):
            scalars = {"Loss/surrogate": 0.1}
            if it in totals:
                for name, total in zip(("prism", "cylinder"), totals[it], strict=True):
                    scalars |= {f"Eval/{name}/total_success": total, f"Eval/{name}/indetermination": it / 1000}
            writer.log_iteration(it, scalars)
    text = held_out_table([run])
    assert f"## {run}\n\n256 episodes per object, seed 1000." in text
    assert "| iteration | env steps | prism | cylinder | mean |" in text
    assert "| 0 | 100,000 | 50.0 [0.0] | 70.0 [0.0] | 60.0 |" in text
    assert "| 5 | 600,000 | 90.0 [0.5] | 80.0 [0.5] | 85.0 |" in text
    assert "| 10 | 1,100,000 | 60.0 [1.0] | 90.0 [1.0] | 75.0 |" in text
    assert "Highest mean: iteration 5 (`model_5.pt`), 85.0 %." in text


def test_cli_writes_the_figures_and_never_overwrites(runs, evals, tmp_path):
    out = tmp_path / "figs"
    write_run(evaluated := tmp_path / "evaluated", "dq", 2, evaluated=("prism",))
    command = [sys.executable, "-m", "handover.report", *map(str, runs), str(evaluated), str(evals),
               "--out-dir", str(out)]  # fmt: skip
    result = subprocess.run(command, cwd=REPO_DIR, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "reward_curves.png: panels DQ, EULER" in result.stdout
    assert "distance_minimisation.png: panels DQ: global" in result.stdout
    assert "held_out_curves.png: panels prism\n" in result.stdout  # the evaluated run alone
    assert f"held_out.md: runs {evaluated}\n" in result.stdout
    assert "| 15 | 1,024 | 15.0 [1.0] | 15.0 |" in (out / "held_out.md").read_text()
    assert png_size(out / "reward_curves.png") == (2 * 4.5 * 120, 3.5 * 120)
    assert png_size(out / "held_out_curves.png") == (4.5 * 120, 3.5 * 120)
    assert png_size(out / "distance_minimisation.png") == (13.5 * 120, 2 * 3.2 * 120)
    summary = json.loads((out / "distance_minimisation.json").read_text())
    assert summary["relative_reduction"]["dq"]["rotation"] == pytest.approx(0.5)
    again = subprocess.run(command, cwd=REPO_DIR, capture_output=True, text=True, timeout=120)
    assert again.returncode != 0
    written = "reward_curves.png, held_out_curves.png, held_out.md, distance_minimisation.png"
    assert f"already holds {written}" in again.stderr
